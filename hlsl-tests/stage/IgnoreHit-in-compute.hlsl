//@ test: check
// Generated from spec/stages.md: `IgnoreHit` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    IgnoreHit();
//  ^^^^^^^^^ error[E0400]: `IgnoreHit` is not available in compute: Entry → IgnoreHit
//  = `IgnoreHit` is available in: anyhit
}
