//@ test: check
// Generated from spec/stages.md: `AllMemoryBarrier` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    AllMemoryBarrier();
//  ^^^^^^^^^^^^^^^^ error[E0400]: `AllMemoryBarrier` is not available in raygeneration: Entry → AllMemoryBarrier
//  = `AllMemoryBarrier` is available in: compute
}
