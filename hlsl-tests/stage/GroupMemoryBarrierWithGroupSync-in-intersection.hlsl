//@ test: check
// Generated from spec/stages.md: `GroupMemoryBarrierWithGroupSync` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    GroupMemoryBarrierWithGroupSync();
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `GroupMemoryBarrierWithGroupSync` is not available in intersection: Entry → GroupMemoryBarrierWithGroupSync
//  = `GroupMemoryBarrierWithGroupSync` is available in: compute
}
