//@ test: check
// Generated from spec/stages.md: `AllMemoryBarrierWithGroupSync` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    AllMemoryBarrierWithGroupSync();
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `AllMemoryBarrierWithGroupSync` is not available in raygeneration: Entry → AllMemoryBarrierWithGroupSync
//  = `AllMemoryBarrierWithGroupSync` is available in: compute
}
