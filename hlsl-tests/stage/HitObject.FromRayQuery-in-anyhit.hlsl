//@ test: check
// Generated from spec/stages.md: `dx::HitObject::FromRayQuery` is not available in anyhit shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("anyhit")]
void Entry(inout P p, in A a) {
    P q = (P)0;
    RayQuery<RAY_FLAG_NONE> fq;
    dx::HitObject::FromRayQuery(fq);
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `dx::HitObject::FromRayQuery` is not available in anyhit: Entry → dx::HitObject::FromRayQuery
//  = `dx::HitObject::FromRayQuery` is available in: raygeneration, closesthit, miss
}
