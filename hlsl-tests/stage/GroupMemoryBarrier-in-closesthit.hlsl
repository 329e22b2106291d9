//@ test: check
// Generated from spec/stages.md: `GroupMemoryBarrier` is not available in closesthit shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("closesthit")]
void Entry(inout P p, in A a) {
    P q = (P)0;
    GroupMemoryBarrier();
//  ^^^^^^^^^^^^^^^^^^ error[E0400]: `GroupMemoryBarrier` is not available in closesthit: Entry → GroupMemoryBarrier
//  = `GroupMemoryBarrier` is available in: compute
}
