//@ test: check
// Generated from spec/stages.md: `DeviceMemoryBarrierWithGroupSync` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    DeviceMemoryBarrierWithGroupSync();
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `DeviceMemoryBarrierWithGroupSync` is not available in intersection: Entry → DeviceMemoryBarrierWithGroupSync
//  = `DeviceMemoryBarrierWithGroupSync` is available in: compute
}
