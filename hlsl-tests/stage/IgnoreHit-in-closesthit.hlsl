//@ test: check
// Generated from spec/stages.md: `IgnoreHit` is not available in closesthit shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("closesthit")]
void Entry(inout P p, in A a) {
    P q = (P)0;
    IgnoreHit();
//  ^^^^^^^^^ error[E0400]: `IgnoreHit` is not available in closesthit: Entry → IgnoreHit
//  = `IgnoreHit` is available in: anyhit
}
