//@ test: check
// Generated from spec/stages.md: `dx::HitObject::MakeMiss` is not available in callable shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("callable")]
void Entry(inout P p) {
    P q = (P)0;
    RayDesc mr = (RayDesc)0;
    dx::HitObject::MakeMiss(0, 0, mr);
//  ^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `dx::HitObject::MakeMiss` is not available in callable: Entry → dx::HitObject::MakeMiss
//  = `dx::HitObject::MakeMiss` is available in: raygeneration, closesthit, miss
}
