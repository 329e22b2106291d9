//@ test: run
//@ dispatch: 1x1x1
//@ buffer: Out = 1
// A RayQuery whose type lacks RAYQUERY_FLAG_ALLOW_OPACITY_MICROMAPS meeting an opacity
// micromap is a run-time error naming the flag ([policy]: DXR leaves it undefined).
/*@run
[[scene.blas]]
name = "tri"
[[scene.blas.geometry]]
positions = [[-4.0, -4.0, 5.0], [4.0, -4.0, 5.0], [-4.0, 4.0, 5.0]]
indices = [[0, 1, 2]]
omm = { maps = [{ format = 2, level = 0, states = [1] }] }
[[scene.instance]]
blas = "tri"
*/
RaytracingAccelerationStructure scene;
RWStructuredBuffer<uint> Out;

[shader("raygeneration")]
void RG() {
    RayDesc r = { float3(-3, -3, 0), 0, float3(0, 0, 1), 100 };
    RayQuery<RAY_FLAG_NONE> q;
    q.TraceRayInline(scene, RAY_FLAG_NONE, 0xFF, r);
    q.Proceed();
    Out[0] = q.CommittedStatus();
}
//@ expect-run-error: declare it RayQuery<FLAGS, RAYQUERY_FLAG_ALLOW_OPACITY_MICROMAPS>
