//@ test: check
// Generated from spec/stages.md: `QuadReadAcrossDiagonal` is not available in anyhit shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("anyhit")]
void Entry(inout P p, in A a) {
    P q = (P)0;
    uint v = QuadReadAcrossDiagonal(1u);
//           ^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `QuadReadAcrossDiagonal` is not available in anyhit: Entry → QuadReadAcrossDiagonal
//           = `QuadReadAcrossDiagonal` is available in: compute
}
