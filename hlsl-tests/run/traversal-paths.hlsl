//@ test: run
//@ dispatch: 8
//@ buffer: Out = 48
//@ expect-opaque-rays: 5
// Which TraceRays take the opaque-triangle path (spec/pipeline.md, "Traversal paths"), and that
// it finds what the visitor finds. Two opaque quads on the ray's line: instance 0 at z = 4
// (mask 1, front-facing), instance 1 at z = 2 (mask 2, front_ccw: back-facing). The pipeline
// has an any-hit shader, but every triangle is opaque. Per thread x, six words: t, instance,
// primitive, hit kind, any-hit calls, the hit group that ran (-1 on a miss).
// 0: no flags: the nearest, instance 1 (back face, 255). Opaque path.
// 1: ACCEPT_FIRST_HIT_AND_END_SEARCH: the first found in instance order, instance 0. Opaque path.
// 2: CULL_BACK_FACING_TRIANGLES: instance 1 culled, instance 0 hit. Visitor.
// 3: FORCE_NON_OPAQUE: any-hit runs for both quads. Visitor.
// 4: mask 2: instance 1 only. Opaque path.
// 5: the ray points away: a miss. Opaque path.
// 6: RayContributionToHitGroupIndex 1: hit group 1 runs. Opaque path.
// 7: SKIP_TRIANGLES: a miss. Visitor.
/*@run
[pipeline]
hit_groups = [{ closest_hit = "CH", any_hit = "AH" }, { closest_hit = "CH1" }]
[[scene.blas]]
name = "quad"
[[scene.blas.geometry]]
opaque = true
positions = [[-1.0, -1.0, 0.0], [-1.0, 1.0, 0.0], [1.0, 1.0, 0.0], [1.0, -1.0, 0.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.instance]]
blas = "quad"
mask = 1
transform = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 4.0]]
[[scene.instance]]
blas = "quad"
mask = 2
flags = ["front_ccw"]
transform = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 2.0]]
*/
RaytracingAccelerationStructure scene;
RWStructuredBuffer<float> Out;
struct P { float t; float instance; float primitive; float kind; float ah; float group; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    static const uint flags[8] = {
        RAY_FLAG_NONE, RAY_FLAG_ACCEPT_FIRST_HIT_AND_END_SEARCH,
        RAY_FLAG_CULL_BACK_FACING_TRIANGLES, RAY_FLAG_FORCE_NON_OPAQUE, RAY_FLAG_NONE,
        RAY_FLAG_NONE, RAY_FLAG_NONE, RAY_FLAG_SKIP_TRIANGLES
    };
    RayDesc r = { float3(0.25, -0.5, 0), 0.0, float3(0, 0, x == 5 ? -1 : 1), 100.0 };
    P p = { -1, -1, -1, -1, 0, -1 };
    TraceRay(scene, flags[x], x == 4 ? 2 : 0xFF, x == 6 ? 1 : 0, 1, 0, r, p);
    Out[x * 6 + 0] = p.t;
    Out[x * 6 + 1] = p.instance;
    Out[x * 6 + 2] = p.primitive;
    Out[x * 6 + 3] = p.kind;
    Out[x * 6 + 4] = p.ah;
    Out[x * 6 + 5] = p.group;
}

void shade(inout P p, float group) {
    p.t = RayTCurrent();
    p.instance = InstanceIndex();
    p.primitive = PrimitiveIndex();
    p.kind = HitKind();
    p.group = group;
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) { shade(p, 0); }

[shader("closesthit")]
void CH1(inout P p, BuiltInTriangleIntersectionAttributes a) { shade(p, 1); }

[shader("anyhit")]
void AH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.ah++; }

[shader("miss")]
void Miss(inout P p) { p.t = RayTCurrent(); }
//@ expect-buffer: Out = 2 1 1 255 0 0
//@ expect-buffer: Out = 4 0 1 254 0 0
//@ expect-buffer: Out = 4 0 1 254 0 0
//@ expect-buffer: Out = 2 1 1 255 2 0
//@ expect-buffer: Out = 2 1 1 255 0 0
//@ expect-buffer: Out = 100 -1 -1 -1 0 -1
//@ expect-buffer: Out = 2 1 1 255 0 1
//@ expect-buffer: Out = 100 -1 -1 -1 0 -1
