//@ test: check
// Generated from spec/stages.md: `QuadReadAcrossX` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    uint v = QuadReadAcrossX(1u);
//           ^^^^^^^^^^^^^^^ error[E0400]: `QuadReadAcrossX` is not available in intersection: Entry → QuadReadAcrossX
//           = `QuadReadAcrossX` is available in: compute
}
