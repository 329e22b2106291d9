//@ test: check
// Generated from spec/stages.md: `dx::HitObject::MakeNop` is not available in callable shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("callable")]
void Entry(inout P p) {
    P q = (P)0;
    dx::HitObject::MakeNop();
//  ^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `dx::HitObject::MakeNop` is not available in callable: Entry → dx::HitObject::MakeNop
//  = `dx::HitObject::MakeNop` is available in: raygeneration, closesthit, miss
}
