//@ test: run
//@ dispatch: 1x1x1
// Inline ray tracing from a compute shader (fact sheet §8: RayQuery is allowed in every stage,
// compute included). One group of 4 threads shoots rays along +z at x = −1.5, −0.5, 0.5, 1.5
// through a quad that spans −1 ≤ x ≤ 1 at z = 5 (instance ID 9): the middle two hit at t = 5,
// the outer two miss (COMMITTED_NOTHING). The `shader` = "compute" attribute form is used here;
// compute-system-values.hlsl uses the bare [numthreads] form.
/*@run
[[scene.blas]]
name = "quad"
[[scene.blas.geometry]]
opaque = true
positions = [[-1.0, -1.0, 5.0], [-1.0, 1.0, 5.0], [1.0, 1.0, 5.0], [1.0, -1.0, 5.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.instance]]
blas = "quad"
id = 9
*/
RaytracingAccelerationStructure scene;
RWStructuredBuffer<float4> Hits;

[shader("compute")]
[numthreads(4, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    RayDesc r;
    r.Origin = float3(id.x - 1.5, 0.25, 0);
    r.Direction = float3(0, 0, 1);
    r.TMin = 0;
    r.TMax = 100;
    RayQuery<RAY_FLAG_NONE> q;
    q.TraceRayInline(scene, 0, 0xFF, r);
    while (q.Proceed()) {
    }
    uint status = q.CommittedStatus();
    float t = status == COMMITTED_TRIANGLE_HIT ? q.CommittedRayT() : -1;
    uint inst = status == COMMITTED_TRIANGLE_HIT ? q.CommittedInstanceID() : 0;
    Hits[id.x] = float4(status, t, inst, 0);
}
//@ expect-buffer: Hits = 0 -1 0 0   1 5 9 0   1 5 9 0   0 -1 0 0
