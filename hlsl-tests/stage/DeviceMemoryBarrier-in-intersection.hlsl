//@ test: check
// Generated from spec/stages.md: `DeviceMemoryBarrier` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    DeviceMemoryBarrier();
//  ^^^^^^^^^^^^^^^^^^^ error[E0400]: `DeviceMemoryBarrier` is not available in intersection: Entry → DeviceMemoryBarrier
//  = `DeviceMemoryBarrier` is available in: compute
}
