//@ test: check
// Generated from spec/stages.md: `dx::HitObject` is not available in anyhit shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("anyhit")]
void Entry(inout P p, in A a) {
    P q = (P)0;
    dx::HitObject h;
//  ^^^^^^^^^^^^^ error[E0400]: `dx::HitObject` is not available in anyhit: Entry → dx::HitObject
//  = `dx::HitObject` is available in: raygeneration, closesthit, miss
}
