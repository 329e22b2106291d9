//@ test: check
// Generated from spec/stages.md: `dx::HitObject::Invoke` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    dx::HitObject ih;
//  ^^^^^^^^^^^^^ error[E0400]: `dx::HitObject` is not available in intersection: Entry → dx::HitObject
//  = `dx::HitObject` is available in: raygeneration, closesthit, miss
    dx::HitObject::Invoke(ih, q);
//  ^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `dx::HitObject::Invoke` is not available in intersection: Entry → dx::HitObject::Invoke
//  = `dx::HitObject::Invoke` is available in: raygeneration, closesthit, miss
}
