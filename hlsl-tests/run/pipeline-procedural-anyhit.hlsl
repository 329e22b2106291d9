//@ test: run
//@ size: 3x1
//@ trace: 1,0
// Procedural hits with an any-hit shader (fact sheet §5.1 step 6, §5.2): the intersection
// shader reports three hits in one call; the any-hit shader ignores the first and accepts the
// rest, counting its calls. Pixel 1 ends the search in the any-hit shader with
// AcceptHitAndEndSearch, which also ends the intersection shader (its later ReportHit calls
// never happen). Pixel 2 traces a mirrored instance (negative determinant): facing is decided
// in object space, so its triangle still shows its front face.
/*@run
[pipeline]
max_recursion_depth = 1
hit_groups = [
    { closest_hit = "BoxHit", any_hit = "BoxAH", intersection = "BoxIS" },
    { closest_hit = "TriHit" },
]
[[scene.blas]]
name = "box"
[[scene.blas.geometry]]
aabbs = [[-1.0, -1.0, 4.0, 1.0, 1.0, 6.0]]
[[scene.blas]]
name = "tri"
[[scene.blas.geometry]]
positions = [[-1.0, -1.0, 0.0], [-1.0, 1.0, 0.0], [1.0, 1.0, 0.0], [1.0, -1.0, 0.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.instance]]
blas = "box"
mask = 1
[[scene.instance]]
blas = "tri"
transform = [[-1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 20.0]]
contribution = 1
mask = 2
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float t; float calls; float reported; float kind; };
struct A { float which; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r = { float3(0, 0, 0), 0.0, float3(0, 0, 1), 100.0 };
    P p = { -1, 0, 0, -1 };
    TraceRay(scene, RAY_FLAG_NONE, x == 2 ? 2 : 1, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = float4(p.t, p.calls, p.reported, p.kind);
}

[shader("intersection")]
void BoxIS() {
    A a;
    a.which = 0; ReportHit(5.5, 1, a);
    a.which = 1; ReportHit(5.0, 2, a);
    a.which = 2; ReportHit(4.5, 3, a);
    // Outside [TMin, RayTCurrent]: rejected before any-hit.
    a.which = 3; ReportHit(50.0, 4, a);
}

[shader("anyhit")]
void BoxAH(inout P p, A a) {
    p.calls += 1;
    p.reported = a.which;
    if (a.which == 0) IgnoreHit();
    if (DispatchRaysIndex().x == 1 && a.which == 1) AcceptHitAndEndSearch();
}

[shader("closesthit")]
void BoxHit(inout P p, A a) { p.t = RayTCurrent(); p.kind = HitKind(); p.reported = a.which; }

[shader("closesthit")]
void TriHit(inout P p, BuiltInTriangleIntersectionAttributes a) { p.t = RayTCurrent(); p.kind = HitKind(); }

[shader("miss")]
void Miss(inout P p) { p.t = 0; }
//@ expect-pixel: 0 0 = 4.5 3 2 3
//@ expect-pixel: 1 0 = 5 2 1 2
//@ expect-pixel: 2 0 = 20 0 0 254
// The pipeline trace of pixel 1 (`--trace 1,0`): AcceptHitAndEndSearch ends the
// intersection shader after its second ReportHit.
//@ expect-print: [1, 0, 0] trace: TraceRay from raygeneration `RG` (depth 1): origin (0, 0, 0) direction (0, 0, 1) t [0, 100] flags 0x0 mask 0x01 hit groups 0 + 1×geometry + instance, miss 0
//@ expect-print: [1, 0, 0] trace:   candidate: instance 0 geometry 0 primitive 0: procedural box: non-opaque, hit group 0
//@ expect-print: [1, 0, 0] trace:     intersection `BoxIS`
//@ expect-print: [1, 0, 0] trace:     ReportHit(t=5.5, kind 1)
//@ expect-print: [1, 0, 0] trace:       any-hit `BoxAH`: IgnoreHit
//@ expect-print: [1, 0, 0] trace:     ReportHit(t=5, kind 2)
//@ expect-print: [1, 0, 0] trace:       any-hit `BoxAH`: AcceptHitAndEndSearch
//@ expect-print: [1, 0, 0] trace:   closest hit: instance 0 geometry 0 primitive 0 t=5 hit kind 2 hit group 0
//@ expect-print: [1, 0, 0] trace:   closesthit `BoxHit` (record 0)
//@ expect-print: [1, 0, 0] trace:   payload after closesthit: 5 (0x40a00000), 2 (0x40000000), 1 (0x3f800000), 2 (0x40000000)
