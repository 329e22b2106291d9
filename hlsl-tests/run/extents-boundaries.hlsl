//@ test: run
//@ size: 6x1
// Extents at their boundaries (fact sheet §5.5): triangles are hit only for TMin < t < TMax,
// procedural hits are accepted for TMin ≤ t ≤ RayTCurrent. A quad lies at z = 2 (instance 0,
// mask 1); a box (instance 1, mask 2) whose intersection shader reports t = RayTMin() on
// pixel 3 and t = RayTCurrent() on pixel 4.
// 0: quad, TMax = 2 → miss; 1: quad, TMin = 2 → miss; 2: quad, TMax just above 2 → hit at 2;
// 3: box, report at TMin = 5 → hit at 5; 4: box, report at RayTCurrent = TMax = 7 → hit at 7;
// 5: a hit group with no shaders on the quad: the hit commits, yet no closest-hit or miss runs.
/*@run
[pipeline]
hit_groups = [{ closest_hit = "CH" }, { closest_hit = "BoxCH", intersection = "IS" }, {}]
[[scene.blas]]
name = "quad"
[[scene.blas.geometry]]
opaque = true
positions = [[-1.0, -1.0, 2.0], [-1.0, 1.0, 2.0], [1.0, 1.0, 2.0], [1.0, -1.0, 2.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.blas]]
name = "box"
[[scene.blas.geometry]]
opaque = true
aabbs = [[-1.0, -1.0, 4.0, 1.0, 1.0, 8.0]]
[[scene.instance]]
blas = "quad"
mask = 1
[[scene.instance]]
blas = "box"
mask = 2
contribution = 1
[[scene.instance]]
blas = "quad"
mask = 4
contribution = 2
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float t; float who; };
struct A { float unused; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r = { float3(0.25, -0.5, 0), 0.0, float3(0, 0, 1), 100.0 };
    uint mask = 1;
    if (x == 0) r.TMax = 2.0;
    if (x == 1) { r.TMin = 2.0; r.TMax = 10.0; }
    if (x == 2) r.TMax = 2.0001;
    if (x == 3 || x == 4) { mask = 2; r.TMin = 5.0; r.TMax = 7.0; }
    if (x == 5) mask = 4;
    P p = { -2, -2 };
    TraceRay(scene, RAY_FLAG_NONE, mask, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = float4(p.t, p.who, 0, 1);
}

[shader("intersection")]
void IS() {
    A a = { 0 };
    ReportHit(DispatchRaysIndex().x % 2 == 1 ? RayTMin() : RayTCurrent(), 0, a);
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.t = RayTCurrent(); p.who = 0; }

[shader("closesthit")]
void BoxCH(inout P p, A a) { p.t = RayTCurrent(); p.who = 1; }

[shader("miss")]
void Miss(inout P p) { p.t = -1; p.who = -1; }
//@ expect-pixel: 0 0 = -1 -1 0 1
//@ expect-pixel: 1 0 = -1 -1 0 1
//@ expect-pixel: 2 0 = 2 0 0 1
//@ expect-pixel: 3 0 = 5 1 0 1
//@ expect-pixel: 4 0 = 7 1 0 1
//@ expect-pixel: 5 0 = -2 -2 0 1
