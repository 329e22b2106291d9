//@ test: check
// Generated from spec/stages.md: `IgnoreHit` is not available in callable shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("callable")]
void Entry(inout P p) {
    P q = (P)0;
    IgnoreHit();
//  ^^^^^^^^^ error[E0400]: `IgnoreHit` is not available in callable: Entry → IgnoreHit
//  = `IgnoreHit` is available in: anyhit
}
