//@ test: check
// Generated from spec/stages.md: `AllMemoryBarrier` is not available in anyhit shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("anyhit")]
void Entry(inout P p, in A a) {
    P q = (P)0;
    AllMemoryBarrier();
//  ^^^^^^^^^^^^^^^^ error[E0400]: `AllMemoryBarrier` is not available in anyhit: Entry → AllMemoryBarrier
//  = `AllMemoryBarrier` is available in: compute
}
