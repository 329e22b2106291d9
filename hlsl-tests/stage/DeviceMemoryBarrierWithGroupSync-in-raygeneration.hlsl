//@ test: check
// Generated from spec/stages.md: `DeviceMemoryBarrierWithGroupSync` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    DeviceMemoryBarrierWithGroupSync();
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `DeviceMemoryBarrierWithGroupSync` is not available in raygeneration: Entry → DeviceMemoryBarrierWithGroupSync
//  = `DeviceMemoryBarrierWithGroupSync` is available in: compute
}
