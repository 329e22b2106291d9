//@ test: check
// Generated from spec/stages.md: `dx::HitObject::MakeNop` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    dx::HitObject::MakeNop();
//  ^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `dx::HitObject::MakeNop` is not available in compute: Entry → dx::HitObject::MakeNop
//  = `dx::HitObject::MakeNop` is available in: raygeneration, closesthit, miss
}
