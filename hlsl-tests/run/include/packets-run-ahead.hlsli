// The shaders of packets-run-ahead.hlsl and packets-run-past-reach.hlsl: rows below
// TRACED_ROW trace no ray (5); from it on, each thread traces a ray along +z at the floor
// quad, whose closest-hit shader traces a shadow ray towards -z (0 or 1; 7 on a miss).
RaytracingAccelerationStructure scene;
RWStructuredBuffer<uint> Lit;
struct P { uint lit; };
struct S { uint visible; };

[shader("raygeneration")]
void RG() {
    uint2 px = DispatchRaysIndex().xy;
    uint lit = 5;
    if (px.y >= TRACED_ROW) {
        RayDesc r = { float3(-1.35 + 0.3 * px.x, -0.3 + 0.6 * (px.y - TRACED_ROW), 3), 0, float3(0, 0, 1), 100 };
        P p = { 9 };
        TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
        lit = p.lit;
    }
    Lit[px.y * 16 + px.x] = lit;
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) {
    RayDesc s = { WorldRayOrigin() + RayTCurrent() * WorldRayDirection(), 1e-3, float3(0, 0, -1), 100 };
    S v = { 0 };
    TraceRay(scene, RAY_FLAG_ACCEPT_FIRST_HIT_AND_END_SEARCH | RAY_FLAG_SKIP_CLOSEST_HIT_SHADER,
             0xFF, 0, 1, 1, s, v);
    p.lit = v.visible;
}

[shader("miss")]
void Miss(inout P p) { p.lit = 7; }

[shader("miss")]
void ShadowMiss(inout S v) { v.visible = 1; }
