//@ test: check
// Generated from spec/stages.md: `AllMemoryBarrierWithGroupSync` is not available in callable shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("callable")]
void Entry(inout P p) {
    P q = (P)0;
    AllMemoryBarrierWithGroupSync();
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `AllMemoryBarrierWithGroupSync` is not available in callable: Entry → AllMemoryBarrierWithGroupSync
//  = `AllMemoryBarrierWithGroupSync` is available in: compute
}
