//@ test: run
//@ size: 8x2
//@ trace: 7,0
// Each ray flag changes what it should (fact sheet §3.1, §5.4–§5.7). Along +z lie an opaque
// quad at z = 1 (instance 0), a quad without the opaque flag at z = 2 (instance 1) and a
// procedural box 4 ≤ z ≤ 6 (instance 2) whose intersection shader reports t = 5 with hit kind 1.
// The any-hit shader counts its calls and accepts (the box is not opaque either, so it runs for
// the box's hit at RayTCurrent 5). Pixel x traces with:
// 0 NONE: the near quad, no any-hit; 1 SKIP_TRIANGLES: the box; 2 CULL_OPAQUE: the far quad,
// one any-hit; 3 CULL_NON_OPAQUE: the near quad; 4 FORCE_NON_OPAQUE: the near quad, one any-hit;
// 5 SKIP_CLOSEST_HIT_SHADER: a hit, yet neither closest-hit nor miss runs; 6
// CULL_FRONT_FACING_TRIANGLES: both quads face the ray, so the box; 7: a ray along -z with
// MissShaderIndex 1. Row 0 shows (t, InstanceIndex, any-hit calls, HitKind); row 1 shows
// RayTCurrent as the any-hit, intersection and miss shaders saw it (0 when they did not run).
/*@run
[pipeline]
miss = ["Miss0", "Miss1"]
hit_groups = [
    { closest_hit = "CH", any_hit = "AH" },
    { closest_hit = "BoxCH", any_hit = "BoxAH", intersection = "IS" },
]
[[scene.blas]]
name = "near"
[[scene.blas.geometry]]
opaque = true
positions = [[-1.0, -1.0, 1.0], [-1.0, 1.0, 1.0], [1.0, 1.0, 1.0], [1.0, -1.0, 1.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.blas]]
name = "far"
[[scene.blas.geometry]]
positions = [[-1.0, -1.0, 2.0], [-1.0, 1.0, 2.0], [1.0, 1.0, 2.0], [1.0, -1.0, 2.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.blas]]
name = "box"
[[scene.blas.geometry]]
aabbs = [[-1.0, -1.0, 4.0, 1.0, 1.0, 6.0]]
[[scene.instance]]
blas = "near"
[[scene.instance]]
blas = "far"
[[scene.instance]]
blas = "box"
contribution = 1
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float t; float inst; float ah; float kind; float ahT; float isT; float missT; };
struct A { float isT; };

[shader("raygeneration")]
void RG() {
    uint2 px = DispatchRaysIndex().xy;
    const uint flags[8] = {
        RAY_FLAG_NONE, RAY_FLAG_SKIP_TRIANGLES, RAY_FLAG_CULL_OPAQUE, RAY_FLAG_CULL_NON_OPAQUE,
        RAY_FLAG_FORCE_NON_OPAQUE, RAY_FLAG_SKIP_CLOSEST_HIT_SHADER,
        RAY_FLAG_CULL_FRONT_FACING_TRIANGLES, RAY_FLAG_NONE };
    RayDesc r = { float3(0.25, -0.5, 0), 0.0, float3(0, 0, px.x == 7 ? -1 : 1), 100.0 };
    P p = { -1, -1, 0, -1, 0, 0, 0 };
    TraceRay(scene, flags[px.x], 0xFF, 0, 0, px.x == 7 ? 1 : 0, r, p);
    outTex[px] = px.y == 0 ? float4(p.t, p.inst, p.ah, p.kind) : float4(p.ahT, p.isT, p.missT, 0);
}

[shader("anyhit")]
void AH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.ah++; p.ahT = RayTCurrent(); }

[shader("intersection")]
void IS() {
    // The payload is not visible here: pass RayTCurrent on through the hit's attributes.
    A a = { RayTCurrent() };
    ReportHit(5.0, 1, a);
}

[shader("anyhit")]
void BoxAH(inout P p, A a) { p.ah++; p.ahT = RayTCurrent(); }

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) {
    p.t = RayTCurrent(); p.inst = InstanceIndex(); p.kind = HitKind();
}

[shader("closesthit")]
void BoxCH(inout P p, A a) {
    p.t = RayTCurrent(); p.inst = InstanceIndex(); p.kind = HitKind();
    p.isT = a.isT;
}

[shader("miss")]
void Miss0(inout P p) { p.missT = RayTCurrent(); p.kind = 100; }

[shader("miss")]
void Miss1(inout P p) { p.missT = RayTCurrent(); p.kind = 200; }
//@ expect-pixel: 0 0 = 1 0 0 254
//@ expect-pixel: 1 0 = 5 2 1 1
//@ expect-pixel: 2 0 = 2 1 1 254
//@ expect-pixel: 3 0 = 1 0 0 254
//@ expect-pixel: 4 0 = 1 0 1 254
//@ expect-pixel: 5 0 = -1 -1 0 -1
//@ expect-pixel: 6 0 = 5 2 1 1
//@ expect-pixel: 7 0 = -1 -1 0 200
//@ expect-pixel: 0 1 = 0 0 0 0
//@ expect-pixel: 1 1 = 5 100 0 0
//@ expect-pixel: 2 1 = 2 0 0 0
//@ expect-pixel: 4 1 = 1 0 0 0
//@ expect-pixel: 6 1 = 5 100 0 0
//@ expect-pixel: 7 1 = 0 0 100 0
// The pipeline trace of pixel (7, 0) (`--trace 7,0`): MissShaderIndex 1 picks Miss1.
//@ expect-print: [7, 0, 0] trace: TraceRay from raygeneration `RG` (depth 1): origin (0.25, -0.5, 0) direction (0, 0, -1) t [0, 100] flags 0x0 mask 0xff hit groups 0 + 0×geometry + instance, miss 1
//@ expect-print: [7, 0, 0] trace:   miss `Miss1` (record 1)
//@ expect-print: [7, 0, 0] trace:   payload after miss: -1 (0xbf800000), -1 (0xbf800000), 0 (0x00000000), 200 (0x43480000), 0 (0x00000000), 0 (0x00000000), 100 (0x42c80000)
