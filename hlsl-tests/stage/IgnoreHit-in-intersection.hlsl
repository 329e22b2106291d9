//@ test: check
// Generated from spec/stages.md: `IgnoreHit` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    IgnoreHit();
//  ^^^^^^^^^ error[E0400]: `IgnoreHit` is not available in intersection: Entry → IgnoreHit
//  = `IgnoreHit` is available in: anyhit
}
