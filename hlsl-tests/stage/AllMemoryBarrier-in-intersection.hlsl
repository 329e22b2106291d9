//@ test: check
// Generated from spec/stages.md: `AllMemoryBarrier` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    AllMemoryBarrier();
//  ^^^^^^^^^^^^^^^^ error[E0400]: `AllMemoryBarrier` is not available in intersection: Entry → AllMemoryBarrier
//  = `AllMemoryBarrier` is available in: compute
}
