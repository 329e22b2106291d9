//@ test: check
// Generated from spec/stages.md: `QuadReadAcrossX` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    uint v = QuadReadAcrossX(1u);
//           ^^^^^^^^^^^^^^^ error[E0400]: `QuadReadAcrossX` is not available in raygeneration: Entry → QuadReadAcrossX
//           = `QuadReadAcrossX` is available in: compute
}
