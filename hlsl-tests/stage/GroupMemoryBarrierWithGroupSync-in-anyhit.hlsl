//@ test: check
// Generated from spec/stages.md: `GroupMemoryBarrierWithGroupSync` is not available in anyhit shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("anyhit")]
void Entry(inout P p, in A a) {
    P q = (P)0;
    GroupMemoryBarrierWithGroupSync();
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `GroupMemoryBarrierWithGroupSync` is not available in anyhit: Entry → GroupMemoryBarrierWithGroupSync
//  = `GroupMemoryBarrierWithGroupSync` is available in: compute
}
