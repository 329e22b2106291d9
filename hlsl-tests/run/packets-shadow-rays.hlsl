//@ test: run
//@ dispatch: 8x2x1
//@ buffer: Lit = 16
//@ expect-packet-rays: 26
// Rays traced by a closest-hit shader of a packet lane are walked in packets too: each thread
// traces a ray along +z from z = 3 at a floor quad (z = 5) and its closest-hit shader traces a
// shadow ray back along -z (ACCEPT_FIRST_HIT_AND_END_SEARCH | SKIP_CLOSEST_HIT_SHADER; miss
// shader 1 marks it lit) past a blocker quad at z = 2 over x < 0, in the same structure.
// Origins x = -1.05 + 0.3·i, y = -0.3 + 0.6·j. The structure's box spans x from -2 to 1: the
// primary rays of columns 0 to 6 are walked in packets (column 0 misses the floor, column 7
// misses the box), and the shadow rays of the 12 hits: 14 + 12 = 26.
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
    float2 xy = float2(-1.05 + 0.3 * px.x, -0.3 + 0.6 * px.y);
    RayDesc r = { float3(xy, 3), 0, float3(0, 0, 1), 100 };
    P p = { 9 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    Lit[px.y * 8 + px.x] = p.lit;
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
//@ expect-buffer: Lit = 7 0 0 0 1 1 1 7 7 0 0 0 1 1 1 7
