//@ test: check
// Generated from spec/stages.md: `DeviceMemoryBarrierWithGroupSync` is not available in callable shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("callable")]
void Entry(inout P p) {
    P q = (P)0;
    DeviceMemoryBarrierWithGroupSync();
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `DeviceMemoryBarrierWithGroupSync` is not available in callable: Entry → DeviceMemoryBarrierWithGroupSync
//  = `DeviceMemoryBarrierWithGroupSync` is available in: compute
}
