//@ test: check
// Generated from spec/stages.md: `dx::HitObject` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    dx::HitObject h;
//  ^^^^^^^^^^^^^ error[E0400]: `dx::HitObject` is not available in compute: Entry → dx::HitObject
//  = `dx::HitObject` is available in: raygeneration, closesthit, miss
}
