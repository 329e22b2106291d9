//@ test: check
// Generated from spec/stages.md: `GroupMemoryBarrierWithGroupSync` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    GroupMemoryBarrierWithGroupSync();
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `GroupMemoryBarrierWithGroupSync` is not available in raygeneration: Entry → GroupMemoryBarrierWithGroupSync
//  = `GroupMemoryBarrierWithGroupSync` is available in: compute
}
