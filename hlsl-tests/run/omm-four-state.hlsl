//@ test: run
//@ dispatch: 4x4x1
//@ buffer: Out = 32
//@ expect-omm: 10 10
// Opacity micromaps (DXR 1.2) on one non-opaque triangle with an any-hit shader, in front of
// an opaque wall. Its 4-state level-1 map has, in curve order, the micro-triangles near
// vertex 0, the middle one, near vertex 1 and near vertex 2: transparent, unknown-transparent,
// opaque, unknown-opaque. Ray x (0 to 3) crosses micro-triangle x; row y:
//   y = 0: 4-state: transparent lets the ray through to the wall with no any-hit shader;
//          the unknown ones run the any-hit shader (which accepts); opaque commits alone.
//   y = 1: RAY_FLAG_FORCE_OMM_2_STATE: unknown-transparent is transparent, unknown-opaque
//          opaque; no any-hit shader runs.
//   y = 2: an instance with DISABLE_OMMS: the geometry's non-opaque flag decides again, so
//          every micro-triangle runs the any-hit shader.
//   y = 3: an instance with FORCE_OMM_2_STATE: as y = 1.
// Per ray: any-hit invocations, and what it hit (1 the triangle, 2 the wall). The micromaps
// decided 10 candidates, each of which would have run the any-hit shader without them.
/*@run
[pipeline]
flags = ["allow_opacity_micromaps"]
hit_groups = [{ closest_hit = "Triangle", any_hit = "AH" }, { closest_hit = "Wall" }]
miss = ["Miss"]
[[scene.blas]]
name = "tri"
[[scene.blas.geometry]]
opaque = false
positions = [[-4.0, -4.0, 5.0], [4.0, -4.0, 5.0], [-4.0, 4.0, 5.0]]
indices = [[0, 1, 2]]
omm = { maps = [{ format = 4, level = 1, states = [0, 2, 1, 3] }] }
[[scene.blas]]
name = "wall"
[[scene.blas.geometry]]
opaque = true
positions = [[-1000.0, -1000.0, 10.0], [-1000.0, 1000.0, 10.0], [1000.0, 1000.0, 10.0], [1000.0, -1000.0, 10.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.instance]]
blas = "tri"
[[scene.instance]]
blas = "tri"
translate = [100.0, 0.0, 0.0]
flags = ["disable_omms"]
[[scene.instance]]
blas = "tri"
translate = [200.0, 0.0, 0.0]
flags = ["force_omm_2_state"]
[[scene.instance]]
blas = "wall"
contribution = 1
*/
RaytracingAccelerationStructure scene;
RWStructuredBuffer<uint> Out;
struct P { uint anyhits; uint what; };

[shader("raygeneration")]
void RG() {
    uint2 id = DispatchRaysIndex().xy;
    // A point inside micro-triangle x: (u, v) barycentrics of the triangle above.
    float2 uv[4] = { float2(0.1, 0.1), float2(0.3, 0.3), float2(0.8, 0.1), float2(0.1, 0.8) };
    float2 p = float2(-4, -4) + 8 * uv[id.x];
    float shift = id.y == 2 ? 100 : (id.y == 3 ? 200 : 0);
    RayDesc r = { float3(p.x + shift, p.y, 0), 0, float3(0, 0, 1), 100 };
    P pl = { 0, 0 };
    uint flags = id.y == 1 ? RAY_FLAG_FORCE_OMM_2_STATE : RAY_FLAG_NONE;
    TraceRay(scene, flags, 0xFF, 0, 1, 0, r, pl);
    uint at = 2 * (4 * id.y + id.x);
    Out[at] = pl.anyhits;
    Out[at + 1] = pl.what;
}

[shader("anyhit")]
void AH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.anyhits += 1; }
[shader("closesthit")]
void Triangle(inout P p, BuiltInTriangleIntersectionAttributes a) { p.what = 1; }
[shader("closesthit")]
void Wall(inout P p, BuiltInTriangleIntersectionAttributes a) { p.what = 2; }
[shader("miss")]
void Miss(inout P p) { p.what = 0; }
//@ expect-buffer: Out = 0 2 1 1 0 1 1 1
//@ expect-buffer: Out = 0 2 0 2 0 1 0 1
//@ expect-buffer: Out = 1 1 1 1 1 1 1 1
//@ expect-buffer: Out = 0 2 0 2 0 1 0 1
