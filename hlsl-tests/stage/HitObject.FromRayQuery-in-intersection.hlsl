//@ test: check
// Generated from spec/stages.md: `dx::HitObject::FromRayQuery` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    RayQuery<RAY_FLAG_NONE> fq;
    dx::HitObject::FromRayQuery(fq);
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `dx::HitObject::FromRayQuery` is not available in intersection: Entry → dx::HitObject::FromRayQuery
//  = `dx::HitObject::FromRayQuery` is available in: raygeneration, closesthit, miss
}
