//@ test: run
//@ size: 2x2
// Reading a candidate when Proceed() returned false (the ray misses everything) is undefined in DXR; the runtime stops
// with an error that names the method instead of returning garbage.
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;

[shader("raygeneration")]
void RG() {
    RayDesc r = { float3(0, 0, -3), 0.0, float3(0, 0, -1), 100.0 };
    RayQuery<RAY_FLAG_NONE> q;
    q.TraceRayInline(scene, RAY_FLAG_NONE, 0xFF, r);
    q.Proceed();
    outTex[DispatchRaysIndex().xy] = float4(q.CandidateTriangleRayT(), 0, 0, 1);
}
//@ expect-run-error: RayQuery.CandidateTriangleRayT() needs a candidate, but the last Proceed() did not return one
