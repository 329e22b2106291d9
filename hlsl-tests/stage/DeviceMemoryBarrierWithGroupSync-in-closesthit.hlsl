//@ test: check
// Generated from spec/stages.md: `DeviceMemoryBarrierWithGroupSync` is not available in closesthit shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("closesthit")]
void Entry(inout P p, in A a) {
    P q = (P)0;
    DeviceMemoryBarrierWithGroupSync();
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `DeviceMemoryBarrierWithGroupSync` is not available in closesthit: Entry → DeviceMemoryBarrierWithGroupSync
//  = `DeviceMemoryBarrierWithGroupSync` is available in: compute
}
