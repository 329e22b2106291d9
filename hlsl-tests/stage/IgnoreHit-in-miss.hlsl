//@ test: check
// Generated from spec/stages.md: `IgnoreHit` is not available in miss shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("miss")]
void Entry(inout P p) {
    P q = (P)0;
    IgnoreHit();
//  ^^^^^^^^^ error[E0400]: `IgnoreHit` is not available in miss: Entry → IgnoreHit
//  = `IgnoreHit` is available in: anyhit
}
