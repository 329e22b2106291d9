//@ test: check
// Generated from spec/stages.md: `GroupMemoryBarrierWithGroupSync` is not available in miss shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("miss")]
void Entry(inout P p) {
    P q = (P)0;
    GroupMemoryBarrierWithGroupSync();
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `GroupMemoryBarrierWithGroupSync` is not available in miss: Entry → GroupMemoryBarrierWithGroupSync
//  = `GroupMemoryBarrierWithGroupSync` is available in: compute
}
