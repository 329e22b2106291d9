//@ test: check
// Generated from spec/stages.md: `dx::HitObject` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    dx::HitObject h;
//  ^^^^^^^^^^^^^ error[E0400]: `dx::HitObject` is not available in intersection: Entry → dx::HitObject
//  = `dx::HitObject` is available in: raygeneration, closesthit, miss
}
