//@ test: check
// Generated from spec/stages.md: `dx::HitObject::MakeMiss` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    RayDesc mr = (RayDesc)0;
    dx::HitObject::MakeMiss(0, 0, mr);
//  ^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `dx::HitObject::MakeMiss` is not available in compute: Entry → dx::HitObject::MakeMiss
//  = `dx::HitObject::MakeMiss` is available in: raygeneration, closesthit, miss
}
