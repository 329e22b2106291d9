//@ test: run
//@ dispatch: 5x1x1
//@ buffer: Out = 15
// Opacity micromaps in inline ray tracing: a RayQuery declared with
// RAYQUERY_FLAG_ALLOW_OPACITY_MICROMAPS applies them as TraceRay does: a transparent
// micro-triangle yields nothing (the ray goes on to the opaque wall at t = 10), an opaque one
// commits itself, an unknown one is a candidate for the shader (which commits it). The
// triangle (z = 5) has the 4-state level-1 map transparent, unknown-transparent, opaque,
// unknown-opaque; ray 4 crosses its second triangle, whose special index -4 makes it wholly
// unknown-opaque. Per ray: the committed t, how many candidates Proceed returned, and the
// committed primitive plus 100 × its instance (the wall is instance 1; ray 0 meets its
// triangle 0, where x + y < 0).
/*@run
[[scene.blas]]
name = "tri"
[[scene.blas.geometry]]
opaque = false
positions = [[-4.0, -4.0, 5.0], [4.0, -4.0, 5.0], [-4.0, 4.0, 5.0], [10.0, -4.0, 5.0], [18.0, -4.0, 5.0], [10.0, 4.0, 5.0]]
indices = [[0, 1, 2], [3, 4, 5]]
omm = { maps = [{ format = 4, level = 1, states = [0, 2, 1, 3] }], indices = [0, -4] }
[[scene.blas]]
name = "wall"
[[scene.blas.geometry]]
opaque = true
positions = [[-1000.0, -1000.0, 10.0], [-1000.0, 1000.0, 10.0], [1000.0, 1000.0, 10.0], [1000.0, -1000.0, 10.0]]
indices = [[0, 1, 3], [1, 2, 3]]
[[scene.instance]]
blas = "tri"
[[scene.instance]]
blas = "wall"
*/
RaytracingAccelerationStructure scene;
RWStructuredBuffer<float> Out;

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    float2 uv[5] = { float2(0.1, 0.1), float2(0.3, 0.3), float2(0.8, 0.1), float2(0.1, 0.8), float2(0.1, 0.1) };
    float2 p = float2(x == 4 ? 10 : -4, -4) + 8 * uv[x];
    RayDesc r = { float3(p, 0), 0, float3(0, 0, 1), 100 };
    RayQuery<RAY_FLAG_NONE, RAYQUERY_FLAG_ALLOW_OPACITY_MICROMAPS> q;
    q.TraceRayInline(scene, RAY_FLAG_NONE, 0xFF, r);
    uint candidates = 0;
    while (q.Proceed()) {
        candidates += 1;
        q.CommitNonOpaqueTriangleHit();
    }
    Out[3 * x] = q.CommittedRayT();
    Out[3 * x + 1] = candidates;
    Out[3 * x + 2] = q.CommittedPrimitiveIndex() + 100 * q.CommittedInstanceIndex();
}
//@ expect-buffer: Out = 10 0 100 5 1 0 5 0 0 5 1 0 5 1 1
