//@ test: run
//@ size: 4x1
//@ trace: 1,0
// Inline ray tracing (fact sheet §8). Along the ray lie an opaque quad (t = 10), a non-opaque
// quad (t = 8) and a procedural box (4 ≤ z ≤ 6). Opaque triangles commit themselves during
// Proceed; the shader decides on the rest. Pixel 0 commits every candidate (the box at t = 5),
// pixel 1 only triangles, pixel 2 nothing, pixel 3 skips boxes and culls non-opaque geometry
// (template flags OR dynamic flags), so nothing comes back to the shader. The query is passed
// to a helper, which drives the caller's state (reference semantics). Pixel 1 also reads the
// committed barycentrics (0.25) and front face (clockwise seen from the origin) of the quad.
/*@run
[pipeline]
hit_groups = []
[[scene.blas]]
name = "opaque"
[[scene.blas.geometry]]
opaque = true
positions = [[-1.0, -1.0, 10.0], [-1.0, 1.0, 10.0], [1.0, 1.0, 10.0], [1.0, -1.0, 10.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.blas]]
name = "glass"
[[scene.blas.geometry]]
positions = [[-1.0, -1.0, 8.0], [-1.0, 1.0, 8.0], [1.0, 1.0, 8.0], [1.0, -1.0, 8.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.blas]]
name = "box"
[[scene.blas.geometry]]
aabbs = [[-1.0, -1.0, 4.0, 1.0, 1.0, 6.0]]
[[scene.instance]]
blas = "opaque"
[[scene.instance]]
blas = "glass"
id = 7
[[scene.instance]]
blas = "box"
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;

uint Drive(RayQuery<RAY_FLAG_NONE> q, uint mode) {
    uint shown = 0;
    while (q.Proceed()) {
        shown++;
        if (q.CandidateType() == CANDIDATE_PROCEDURAL_PRIMITIVE) {
            if (mode == 0) q.CommitProceduralPrimitiveHit(5.0);
        } else if (mode <= 1) {
            q.CommitNonOpaqueTriangleHit();
        }
    }
    return shown;
}

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r = { float3(0.25, -0.5, 0), 0.0, float3(0, 0, 1), 100.0 };
    float4 o;
    if (x < 3) {
        RayQuery<RAY_FLAG_NONE> q;
        q.TraceRayInline(scene, RAY_FLAG_NONE, 0xFF, r);
        uint shown = Drive(q, x);
        o = float4(q.CommittedStatus(), q.CommittedRayT(), q.CommittedInstanceIndex(), shown);
        if (q.CommittedStatus() == COMMITTED_TRIANGLE_HIT && q.CommittedInstanceID() == 7)
            o.w += 10 * q.CommittedTriangleBarycentrics().x + 100 * q.CommittedTriangleFrontFace();
    } else {
        RayQuery<RAY_FLAG_CULL_NON_OPAQUE> q;
        q.TraceRayInline(scene, RAY_FLAG_SKIP_PROCEDURAL_PRIMITIVES, 0xFF, r);
        uint shown = 0;
        while (q.Proceed()) shown++;
        o = float4(q.CommittedStatus(), q.CommittedRayT(), q.RayFlags(), shown);
    }
    outTex[DispatchRaysIndex().xy] = o;
}
//@ expect-pixel: 0 0 = 2 5 2 2
//@ expect-pixel: 1 0 = 1 8 1 104.5
//@ expect-pixel: 2 0 = 1 10 0 2
//@ expect-pixel: 3 0 = 1 10 640 0
// The trace of pixel 1 (`--trace 1,0`): the query's candidates and decisions.
//@ expect-print: [1, 0, 0] trace: RayQuery 0: TraceRayInline: origin (0.25, -0.5, 0) direction (0, 0, 1) t [0, 100] flags 0x0 mask 0xff: 3 candidates after culling
//@ expect-print: [1, 0, 0] trace: RayQuery 0: Proceed() = true: candidate instance 1 geometry 0 primitive 1: triangle t=8 barycentrics (0.25, 0.375) front-facing, non-opaque
//@ expect-print: [1, 0, 0] trace: RayQuery 0: CommitNonOpaqueTriangleHit() at t=8
//@ expect-print: [1, 0, 0] trace: RayQuery 0: Proceed() = true: candidate instance 2 geometry 0 primitive 0: procedural primitive
//@ expect-print: [1, 0, 0] trace: RayQuery 0: Proceed() = false: committed instance 1 geometry 0 primitive 1: triangle t=8 barycentrics (0.25, 0.375) front-facing, non-opaque
