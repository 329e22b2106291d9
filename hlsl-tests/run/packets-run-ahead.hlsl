//@ test: run
//@ dispatch: 16x8x1
//@ buffer: Lit = 128
//@ expect-packet-rays: 28
// Packet lanes run ahead over threads that trace nothing: the 12 blocks (4 × 2 pixels) of rows
// 0 to 5 trace no ray (5; packets-run-past-reach.hlsl has more such blocks than a lane may
// start past the oldest unfinished one), and the 4 blocks of rows 6 and 7 trace a ray each,
// whose closest-hit shader traces a shadow ray (0 or 1; 7 on a miss). Rays go along +z from z =
// 3 at x = -1.35 + 0.3·x at a floor quad (z = 5, x and y in [-1, 1]); a blocker quad at z = 2
// over x < 0 shadows the floor's left half. The structure's box spans x from -2 to 1: 16
// primary rays enter it and the 12 shadow rays of the hits, 28, each walked by the packet path.
/*@run
[pipeline]
hit_groups = [{ closest_hit = "CH" }]
miss = ["Miss", "ShadowMiss"]
max_recursion_depth = 2
[[scene.blas]]
name = "both"
[[scene.blas.geometry]]
positions = [[-1.0, -1.0, 5.0], [-1.0, 1.0, 5.0], [1.0, 1.0, 5.0], [1.0, -1.0, 5.0],
             [-2.0, -2.0, 2.0], [-2.0, 2.0, 2.0], [0.0, 2.0, 2.0], [0.0, -2.0, 2.0]]
indices = [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]]
[[scene.instance]]
blas = "both"
*/
RaytracingAccelerationStructure scene;
RWStructuredBuffer<uint> Lit;
struct P { uint lit; };
struct S { uint visible; };

[shader("raygeneration")]
void RG() {
    uint2 px = DispatchRaysIndex().xy;
    uint lit = 5;
    if (px.y >= 6) {
        RayDesc r = { float3(-1.35 + 0.3 * px.x, -0.3 + 0.6 * (px.y - 6), 3), 0, float3(0, 0, 1), 100 };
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
//@ expect-buffer: Lit = 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 7 7 0 0 0 1 1 1 7 7 7 7 7 7 7 7 7 7 0 0 0 1 1 1 7 7 7 7 7 7 7 7
