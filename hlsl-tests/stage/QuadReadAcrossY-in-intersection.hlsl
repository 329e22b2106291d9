//@ test: check
// Generated from spec/stages.md: `QuadReadAcrossY` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    uint v = QuadReadAcrossY(1u);
//           ^^^^^^^^^^^^^^^ error[E0400]: `QuadReadAcrossY` is not available in intersection: Entry → QuadReadAcrossY
//           = `QuadReadAcrossY` is available in: compute
}
