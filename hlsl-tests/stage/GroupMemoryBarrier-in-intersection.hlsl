//@ test: check
// Generated from spec/stages.md: `GroupMemoryBarrier` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    GroupMemoryBarrier();
//  ^^^^^^^^^^^^^^^^^^ error[E0400]: `GroupMemoryBarrier` is not available in intersection: Entry → GroupMemoryBarrier
//  = `GroupMemoryBarrier` is available in: compute
}
