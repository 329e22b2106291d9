//@ test: check
// Generated from spec/stages.md: `AllMemoryBarrier` is not available in miss shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("miss")]
void Entry(inout P p) {
    P q = (P)0;
    AllMemoryBarrier();
//  ^^^^^^^^^^^^^^^^ error[E0400]: `AllMemoryBarrier` is not available in miss: Entry → AllMemoryBarrier
//  = `AllMemoryBarrier` is available in: compute
}
