//@ test: check
// Generated from spec/stages.md: `QuadReadAcrossDiagonal` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    uint v = QuadReadAcrossDiagonal(1u);
//           ^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `QuadReadAcrossDiagonal` is not available in raygeneration: Entry → QuadReadAcrossDiagonal
//           = `QuadReadAcrossDiagonal` is available in: compute
}
