//@ test: check
// Generated from spec/stages.md: `GroupMemoryBarrierWithGroupSync` is not available in closesthit shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("closesthit")]
void Entry(inout P p, in A a) {
    P q = (P)0;
    GroupMemoryBarrierWithGroupSync();
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `GroupMemoryBarrierWithGroupSync` is not available in closesthit: Entry → GroupMemoryBarrierWithGroupSync
//  = `GroupMemoryBarrierWithGroupSync` is available in: compute
}
