//@ test: check
// Generated from spec/stages.md: `GroupMemoryBarrier` is not available in miss shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("miss")]
void Entry(inout P p) {
    P q = (P)0;
    GroupMemoryBarrier();
//  ^^^^^^^^^^^^^^^^^^ error[E0400]: `GroupMemoryBarrier` is not available in miss: Entry → GroupMemoryBarrier
//  = `GroupMemoryBarrier` is available in: compute
}
