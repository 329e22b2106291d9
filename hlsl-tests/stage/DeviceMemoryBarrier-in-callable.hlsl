//@ test: check
// Generated from spec/stages.md: `DeviceMemoryBarrier` is not available in callable shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("callable")]
void Entry(inout P p) {
    P q = (P)0;
    DeviceMemoryBarrier();
//  ^^^^^^^^^^^^^^^^^^^ error[E0400]: `DeviceMemoryBarrier` is not available in callable: Entry → DeviceMemoryBarrier
//  = `DeviceMemoryBarrier` is available in: compute
}
