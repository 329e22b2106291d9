//@ test: check
// Generated from spec/stages.md: `dx::HitObject::TraceRay` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    RayDesc r = (RayDesc)0;
    dx::HitObject::TraceRay(scene, 0, 0xFF, 0, 1, 0, r, q);
//  ^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `dx::HitObject::TraceRay` is not available in compute: Entry → dx::HitObject::TraceRay
//  = `dx::HitObject::TraceRay` is available in: raygeneration, closesthit, miss
}
