//@ test: check
// Generated from spec/stages.md: `dx::HitObject::MakeMiss` is not available in anyhit shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("anyhit")]
void Entry(inout P p, in A a) {
    P q = (P)0;
    RayDesc mr = (RayDesc)0;
    dx::HitObject::MakeMiss(0, 0, mr);
//  ^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `dx::HitObject::MakeMiss` is not available in anyhit: Entry → dx::HitObject::MakeMiss
//  = `dx::HitObject::MakeMiss` is available in: raygeneration, closesthit, miss
}
