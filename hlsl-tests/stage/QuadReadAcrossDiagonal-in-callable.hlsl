//@ test: check
// Generated from spec/stages.md: `QuadReadAcrossDiagonal` is not available in callable shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("callable")]
void Entry(inout P p) {
    P q = (P)0;
    uint v = QuadReadAcrossDiagonal(1u);
//           ^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `QuadReadAcrossDiagonal` is not available in callable: Entry → QuadReadAcrossDiagonal
//           = `QuadReadAcrossDiagonal` is available in: compute
}
