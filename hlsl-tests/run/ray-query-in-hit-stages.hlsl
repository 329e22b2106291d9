//@ test: run
//@ size: 2x1
// RayQuery works in every stage: the closest-hit shader casts an inline ray along -y from just
// outside its hit point, and the miss shader casts one toward the embedded octahedron. Pixel 0 hits
// the octahedron's vertex at z = -1 (t = 2); its inline ray finds nothing. Pixel 1
// misses; its miss shader's query from (0, 0, -3) along +z commits the nearest of the two faces
// it crosses, at t = 2.
/*@run
[pipeline]
hit_groups = [{ closest_hit = "CH" }]
[[scene.blas]]
name = "o"
[[scene.blas.geometry]]
default = true
opaque = true
[[scene.instance]]
blas = "o"
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float t; float shadow; };

float Inline(float3 o, float3 d) {
    RayQuery<RAY_FLAG_NONE> q;
    RayDesc r = { o, 0.001, d, 100.0 };
    q.TraceRayInline(scene, RAY_FLAG_NONE, 0xFF, r);
    while (q.Proceed()) { }
    return q.CommittedStatus() == COMMITTED_TRIANGLE_HIT ? q.CommittedRayT() : -1;
}

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r = { float3(0, 0, -3), 0.0, x == 0 ? float3(0, 0, 1) : float3(0, 0, -1), 100.0 };
    P p = { 0, 0 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = float4(p.t, p.shadow, 0, 1);
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) {
    p.t = RayTCurrent();
    float3 at = WorldRayOrigin() + RayTCurrent() * WorldRayDirection();
    p.shadow = Inline(at + float3(0, 0, -0.01), float3(0, -1, 0)) < 0 ? 1 : 0;
}

[shader("miss")]
void Miss(inout P p) { p.t = -1; p.shadow = Inline(float3(0, 0, -3), float3(0, 0, 1)); }
//@ expect-pixel: 0 0 = 2 1 0 1
//@ expect-pixel: 1 0 = -1 2 0 1
