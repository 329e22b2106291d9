//@ test: check
// Generated from spec/stages.md: `AllMemoryBarrierWithGroupSync` is not available in anyhit shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("anyhit")]
void Entry(inout P p, in A a) {
    P q = (P)0;
    AllMemoryBarrierWithGroupSync();
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `AllMemoryBarrierWithGroupSync` is not available in anyhit: Entry → AllMemoryBarrierWithGroupSync
//  = `AllMemoryBarrierWithGroupSync` is available in: compute
}
