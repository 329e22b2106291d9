//@ test: check
// Generated from spec/stages.md: `dx::HitObject::FromRayQuery` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    RayQuery<RAY_FLAG_NONE> fq;
    dx::HitObject::FromRayQuery(fq);
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `dx::HitObject::FromRayQuery` is not available in compute: Entry → dx::HitObject::FromRayQuery
//  = `dx::HitObject::FromRayQuery` is available in: raygeneration, closesthit, miss
}
