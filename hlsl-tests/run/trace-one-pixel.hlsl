//@ test: run
//@ size: 2x1
//@ trace: 1,0
// `--trace X,Y` logs what the pipeline does for one pixel, between its printf lines: the
// TraceRay with its arguments, every candidate with its facing, opacity and hit group, what the
// any-hit shader decided, the closest hit, the shader that ran and the payload after it. Here
// an alpha-tested triangle at t = 2 is ignored by its any-hit shader, and the one at t = 5
// (non-opaque too: D3D12 geometries are unless flagged `opaque`) is committed, its hit group
// having no any-hit shader; pixel 0's printf line is skipped.
/*@run
[pipeline]
max_recursion_depth = 1
hit_groups = [{ any_hit = "Cutout" }, { closest_hit = "Hit" }]
[[scene.blas]]
name = "near"
[[scene.blas.geometry]]
opaque = false
positions = [[-1.0, -1.0, 2.0], [-1.0, 3.0, 2.0], [3.0, -1.0, 2.0]]
indices = [[0, 1, 2]]
[[scene.blas]]
name = "far"
[[scene.blas.geometry]]
positions = [[-1.0, -1.0, 5.0], [-1.0, 3.0, 5.0], [3.0, -1.0, 5.0]]
indices = [[0, 1, 2]]
[[scene.instance]]
blas = "near"
[[scene.instance]]
blas = "far"
contribution = 1
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float t; uint hits; };

[shader("raygeneration")]
void RG() {
    uint2 i = DispatchRaysIndex().xy;
    RayDesc r = { float3(0, 0, 0), 0.0, float3(0, 0, 1), 100.0 };
    P p = { -1, 0 };
    printf("tracing from pixel %u", i.x);
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[i] = float4(p.t, p.hits, 0, 1);
}

[shader("anyhit")]
void Cutout(inout P p, BuiltInTriangleIntersectionAttributes a) {
    IgnoreHit();
}

[shader("closesthit")]
void Hit(inout P p, BuiltInTriangleIntersectionAttributes a) {
    p.t = RayTCurrent();
    p.hits += 1;
    printf("hit at t=%g", RayTCurrent());
}

[shader("miss")]
void Miss(inout P p) {
}
//@ expect-pixel: 1 0 = 5 1 0 1
//@ expect-print: [1, 0, 0] RG: tracing from pixel 1
//@ expect-print: [1, 0, 0] trace: TraceRay from raygeneration `RG` (depth 1): origin (0, 0, 0) direction (0, 0, 1) t [0, 100] flags 0x0 mask 0xff hit groups 0 + 1×geometry + instance, miss 0
//@ expect-print: [1, 0, 0] trace:   candidate: instance 0 geometry 0 primitive 0: triangle t=2 barycentrics (0.25, 0.25): front-facing, non-opaque, hit group 0
//@ expect-print: [1, 0, 0] trace:     any-hit `Cutout`: IgnoreHit
//@ expect-print: [1, 0, 0] trace:   candidate: instance 1 geometry 0 primitive 0: triangle t=5 barycentrics (0.25, 0.25): front-facing, non-opaque, hit group 1
//@ expect-print: [1, 0, 0] trace:     committed
//@ expect-print: [1, 0, 0] trace:   closest hit: instance 1 geometry 0 primitive 0 t=5 hit kind 254 hit group 1
//@ expect-print: [1, 0, 0] trace:   closesthit `Hit` (record 1)
//@ expect-print: [1, 0, 0] Hit: hit at t=5
//@ expect-print: [1, 0, 0] trace:   payload after closesthit: 5 (0x40a00000), 1 (0x00000001)
