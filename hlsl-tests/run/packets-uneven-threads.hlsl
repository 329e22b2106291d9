//@ test: run
//@ dispatch: 10x3x1
//@ buffer: Lit = 30
//@ expect-packet-rays: 27
// Packet lanes whose threads trace different numbers of rays: a lane whose thread returns
// goes on into its thread of the next block while the other lanes still trace, and the
// blocks of a 10 × 3 launch are 4 × 2 pixels but at the right and bottom edges. Thread
// (x, y) does by k = (x + 2y) mod 4: 0, no TraceRay (5); 1, one ray (2 on a hit); 2, a ray
// whose closest-hit shader traces a shadow ray (0 or 1); 3, two rays one after the other,
// the second 0.3 to the right (10 × first + second). A miss is 7. Rays go along +z from
// z = 3 at x = -1.35 + 0.3·x at a floor quad (z = 5, x and y in [-1, 1]); a blocker quad at
// z = 2 over x < 0 shadows the floor's left half. The structure's box spans x from -2 to 1:
// 27 rays enter it, each walked by the packet path.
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
struct P { uint lit; uint shadow; };
struct S { uint visible; };

uint Trace(float2 xy, uint shadow) {
    RayDesc r = { float3(xy, 3), 0, float3(0, 0, 1), 100 };
    P p = { 9, shadow };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    return p.lit;
}

[shader("raygeneration")]
void RG() {
    uint2 px = DispatchRaysIndex().xy;
    float2 xy = float2(-1.35 + 0.3 * px.x, -0.6 + 0.6 * px.y);
    uint k = (px.x + 2 * px.y) % 4;
    uint lit = 5;
    if (k == 1) {
        lit = Trace(xy, 0);
    } else if (k == 2) {
        lit = Trace(xy, 1);
    } else if (k == 3) {
        uint first = Trace(xy, 0);
        lit = 10 * first + Trace(xy + float2(0.3, 0), 0);
    }
    Lit[px.y * 10 + px.x] = lit;
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) {
    if (p.shadow == 0) {
        p.lit = 2;
        return;
    }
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
//@ expect-buffer: Lit = 5 7 0 22 5 2 1 27 5 7 7 72 5 2 0 22 5 2 7 77 5 7 0 22 5 2 1 27 5 7
