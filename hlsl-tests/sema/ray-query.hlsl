//@ test: check
// RayQuery template flags are constants; SKIP_CLOSEST_HIT_SHADER is illegal there (fact sheet
// §8), and methods are checked by name and arity.
RaytracingAccelerationStructure scene;

[shader("raygeneration")]
void RG() {
    RayQuery<RAY_FLAG_SKIP_CLOSEST_HIT_SHADER> bad;
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0403]: RAY_FLAG_SKIP_CLOSEST_HIT_SHADER is not allowed in a RayQuery
    RayQuery<RAY_FLAG_NONE> q;
    RayDesc r = { float3(0, 0, 0), 0.0, float3(0, 0, 1), 100.0 };
    q.TraceRayInline(scene, RAY_FLAG_NONE, 0xFF, r);
    q.Procede();
//    ^^^^^^^ error[E0223]: `RayQuery` has no method `Procede`
    q.CommitProceduralPrimitiveHit();
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0234]: `CommitProceduralPrimitiveHit` takes 1 argument, found 0
}
