//@ test: run
//@ size: 4x1
// A closed mesh (the embedded octahedron, non-opaque) crossed through shared vertices and shared
// edges: every crossing is one candidate, never zero (a crack) or two (a double hit). The any-hit
// shader counts candidates and ignores them all, so the ray goes on to the miss shader.
// 0: along +z through the vertices (0, 0, ∓1); 1: along +z at x = 0.3 through the edges in the
// y = 0 plane; 2: along +x at y = 0.25 through the edges in the z = 0 plane; 3: along -y
// through the vertices (0, ±1, 0), where four faces meet each.
/*@run
[pipeline]
hit_groups = [{ any_hit = "Count" }]
[[scene.blas]]
name = "o"
[[scene.blas.geometry]]
default = true
[[scene.instance]]
blas = "o"
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { uint n; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r;
    r.TMin = 0;
    r.TMax = 100;
    if (x == 0) { r.Origin = float3(0, 0, -3); r.Direction = float3(0, 0, 1); }
    else if (x == 1) { r.Origin = float3(0.3, 0, -3); r.Direction = float3(0, 0, 1); }
    else if (x == 2) { r.Origin = float3(-3, 0.25, 0); r.Direction = float3(1, 0, 0); }
    else { r.Origin = float3(0, 3, 0); r.Direction = float3(0, -1, 0); }
    P p = { 0 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = float4(p.n, 0, 0, 1);
}

[shader("anyhit")]
void Count(inout P p, BuiltInTriangleIntersectionAttributes a) { p.n++; IgnoreHit(); }

[shader("miss")]
void Miss(inout P p) { }
//@ expect-pixel: 0 0 = 2 0 0 1
//@ expect-pixel: 1 0 = 2 0 0 1
//@ expect-pixel: 2 0 = 2 0 0 1
//@ expect-pixel: 3 0 = 2 0 0 1
