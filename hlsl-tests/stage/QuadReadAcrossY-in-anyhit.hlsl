//@ test: check
// Generated from spec/stages.md: `QuadReadAcrossY` is not available in anyhit shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("anyhit")]
void Entry(inout P p, in A a) {
    P q = (P)0;
    uint v = QuadReadAcrossY(1u);
//           ^^^^^^^^^^^^^^^ error[E0400]: `QuadReadAcrossY` is not available in anyhit: Entry → QuadReadAcrossY
//           = `QuadReadAcrossY` is available in: compute
}
