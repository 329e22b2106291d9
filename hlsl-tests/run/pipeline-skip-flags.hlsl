//@ test: run
//@ dispatch: 2x1x1
//@ buffer: Out = 4
// The pipeline flag SKIP_TRIANGLES (D3D12_RAYTRACING_PIPELINE_FLAGS, from the library's
// RaytracingPipelineConfig1 here) adds RAY_FLAG_SKIP_TRIANGLES to every TraceRay, without
// showing in RayFlags(): the ray passes the triangle at z = 2 and hits the procedural box
// behind it (z = 4 to 6, the intersection shader reports t at its front). Per ray: what it
// hit (1 the triangle, 2 the box) and RayFlags() in the closest-hit shader (the ray's own:
// 0, then RAY_FLAG_FORCE_OPAQUE for ray 1).
/*@run
[pipeline]
hit_groups = [{ closest_hit = "TriHit" }, { closest_hit = "BoxHit", intersection = "BoxIS" }]
miss = ["Miss"]
[[scene.blas]]
name = "tri"
[[scene.blas.geometry]]
opaque = true
positions = [[-4.0, -4.0, 2.0], [4.0, -4.0, 2.0], [-4.0, 4.0, 2.0]]
indices = [[0, 1, 2]]
[[scene.blas]]
name = "box"
[[scene.blas.geometry]]
aabbs = [[-1.0, -1.0, 4.0, 1.0, 1.0, 6.0]]
[[scene.instance]]
blas = "tri"
[[scene.instance]]
blas = "box"
contribution = 1
*/
RaytracingAccelerationStructure scene;
RWStructuredBuffer<uint> Out;
struct P { uint what; uint flags; };
struct A { float t; };

RaytracingPipelineConfig1 config = { 1, RAYTRACING_PIPELINE_FLAG_SKIP_TRIANGLES };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r = { float3(-0.5, -0.5, 0), 0, float3(0, 0, 1), 100 };
    P p = { 0, 99 };
    TraceRay(scene, x == 1 ? RAY_FLAG_FORCE_OPAQUE : RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    Out[2 * x] = p.what;
    Out[2 * x + 1] = p.flags;
}

[shader("intersection")]
void BoxIS() {
    A a = { 4 };
    ReportHit(4, 0, a);
}

[shader("closesthit")]
void TriHit(inout P p, BuiltInTriangleIntersectionAttributes a) { p.what = 1; p.flags = RayFlags(); }
[shader("closesthit")]
void BoxHit(inout P p, A a) { p.what = 2; p.flags = RayFlags(); }
[shader("miss")]
void Miss(inout P p) { p.what = 3; }
//@ expect-buffer: Out = 2 0 2 1
