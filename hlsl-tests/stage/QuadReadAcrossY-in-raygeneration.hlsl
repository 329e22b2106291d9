//@ test: check
// Generated from spec/stages.md: `QuadReadAcrossY` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    uint v = QuadReadAcrossY(1u);
//           ^^^^^^^^^^^^^^^ error[E0400]: `QuadReadAcrossY` is not available in raygeneration: Entry → QuadReadAcrossY
//           = `QuadReadAcrossY` is available in: compute
}
