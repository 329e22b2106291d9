//@ test: run
//@ size: 5x1
// Instance flags and transforms (fact sheet §3.4, §5.6, §5.7, §7). One quad, seen from the
// front (clockwise) along +z, under four instances selected by mask (pixel x uses mask 1 << x;
// pixel 4 uses instance 0's mask):
// 0: front_ccw, scaled by 2 and moved to z = 3 (the quad at z = 5): back face, t = 5, any-hit runs
//    (the geometry is not opaque); ObjectToWorld4x3()[3].z = 3, WorldToObject3x4()[2].w = -1.5.
// 1: front_ccw + cull_disable, moved to z = 1, traced with CULL_BACK_FACING_TRIANGLES: still hit.
// 2: force_opaque over a non-opaque geometry: no any-hit.
// 3: force_non_opaque over an opaque geometry: any-hit runs.
// 4: instance 0 with CULL_BACK_FACING_TRIANGLES: culled, the miss shader runs.
// Output: (HitKind or 100 on a miss, any-hit calls, ObjectToWorld4x3()[3].z, WorldToObject3x4()[2].w).
/*@run
[pipeline]
hit_groups = [{ closest_hit = "CH", any_hit = "AH" }]
[[scene.blas]]
name = "quad"
[[scene.blas.geometry]]
positions = [[-1.0, -1.0, 1.0], [-1.0, 1.0, 1.0], [1.0, 1.0, 1.0], [1.0, -1.0, 1.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.blas]]
name = "solid"
[[scene.blas.geometry]]
opaque = true
positions = [[-1.0, -1.0, 1.0], [-1.0, 1.0, 1.0], [1.0, 1.0, 1.0], [1.0, -1.0, 1.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.instance]]
blas = "quad"
mask = 1
flags = ["front_ccw"]
transform = [[2.0, 0.0, 0.0, 0.0], [0.0, 2.0, 0.0, 0.0], [0.0, 0.0, 2.0, 3.0]]
[[scene.instance]]
blas = "quad"
mask = 2
flags = ["front_ccw", "cull_disable"]
transform = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 1.0]]
[[scene.instance]]
blas = "quad"
mask = 4
flags = ["force_opaque"]
[[scene.instance]]
blas = "solid"
mask = 8
flags = ["force_non_opaque"]
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float kind; float ah; float a; float b; float t; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r = { float3(0.25, -0.5, 0), 0.0, float3(0, 0, 1), 100.0 };
    uint flags = (x == 1 || x == 4) ? RAY_FLAG_CULL_BACK_FACING_TRIANGLES : RAY_FLAG_NONE;
    P p = { -1, 0, -7, -7, -1 };
    TraceRay(scene, flags, x == 4 ? 1 : 1u << x, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = float4(p.kind, p.ah, p.a, p.b);
    if (x == 0 && p.t != 5) outTex[DispatchRaysIndex().xy] = float4(-1, -1, -1, -1);
}

[shader("anyhit")]
void AH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.ah++; }

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) {
    p.kind = HitKind();
    p.a = ObjectToWorld4x3()[3].z;
    p.b = WorldToObject3x4()[2].w;
    p.t = RayTCurrent();
}

[shader("miss")]
void Miss(inout P p) { p.kind = 100; }
//@ expect-pixel: 0 0 = 255 1 3 -1.5
//@ expect-pixel: 1 0 = 255 1 1 -1
//@ expect-pixel: 2 0 = 254 0 0 0
//@ expect-pixel: 3 0 = 254 1 0 0
//@ expect-pixel: 4 0 = 100 0 -7 -7
