//@ test: check
// Generated from spec/stages.md: `dx::HitObject::TraceRay` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    RayDesc r = (RayDesc)0;
    dx::HitObject::TraceRay(scene, 0, 0xFF, 0, 1, 0, r, q);
//  ^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `dx::HitObject::TraceRay` is not available in intersection: Entry → dx::HitObject::TraceRay
//  = `dx::HitObject::TraceRay` is available in: raygeneration, closesthit, miss
}
