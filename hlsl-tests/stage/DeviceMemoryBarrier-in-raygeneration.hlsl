//@ test: check
// Generated from spec/stages.md: `DeviceMemoryBarrier` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    DeviceMemoryBarrier();
//  ^^^^^^^^^^^^^^^^^^^ error[E0400]: `DeviceMemoryBarrier` is not available in raygeneration: Entry → DeviceMemoryBarrier
//  = `DeviceMemoryBarrier` is available in: compute
}
