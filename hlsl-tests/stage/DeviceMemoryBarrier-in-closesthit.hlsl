//@ test: check
// Generated from spec/stages.md: `DeviceMemoryBarrier` is not available in closesthit shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("closesthit")]
void Entry(inout P p, in A a) {
    P q = (P)0;
    DeviceMemoryBarrier();
//  ^^^^^^^^^^^^^^^^^^^ error[E0400]: `DeviceMemoryBarrier` is not available in closesthit: Entry → DeviceMemoryBarrier
//  = `DeviceMemoryBarrier` is available in: compute
}
