//@ test: check
// Generated from spec/stages.md: `QuadReadAcrossY` is not available in callable shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("callable")]
void Entry(inout P p) {
    P q = (P)0;
    uint v = QuadReadAcrossY(1u);
//           ^^^^^^^^^^^^^^^ error[E0400]: `QuadReadAcrossY` is not available in callable: Entry → QuadReadAcrossY
//           = `QuadReadAcrossY` is available in: compute
}
