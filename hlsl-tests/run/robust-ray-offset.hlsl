//@ test: run
//@ dispatch: 64x64x1
// Secondary-ray origins at every scale (samples/robust-offset/offset_ray.hlsli): a slanted quad
// (normal (1, 2, 3)/√14) is instanced at translations 0, 10^2, 10^4 and 10^5 (masks 1, 2, 4, 8).
// Each thread shoots a primary ray at a random point of each copy; the closest-hit shader
// rebuilds the hit point from the ray and sends three shadow rays back to the side the ray came
// from, which must all miss the quad they start on: from the point with TMin = 0, from the
// point with TMin = 1e-4, and from OffsetRay(point, normal) with TMin = 0. Out[4·k + m] is 1
// when method m had a false hit at scale k (m = 3 counts the primary rays that hit, 4096).
// Measured when written: TMin = 0 self-intersects 42–50% of the shadow rays at every scale;
// TMin = 1e-4 none at 0 and 10^2, 33–34% at 10^4 and 10^5; OffsetRay none.
/*@run
[pipeline]
max_recursion_depth = 2
miss = ["Miss", "ShadowMiss"]
hit_groups = [{ closest_hit = "Hit" }, { }]
[[scene.blas]]
name = "quad"
[[scene.blas.geometry]]
opaque = true
positions = [[-3.0, -3.0, 3.0], [3.0, -3.0, 1.0], [3.0, 3.0, -3.0], [-3.0, 3.0, -1.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.instance]]
blas = "quad"
mask = 1
[[scene.instance]]
blas = "quad"
mask = 2
transform = [[1.0, 0.0, 0.0, 100.0], [0.0, 1.0, 0.0, -100.0], [0.0, 0.0, 1.0, 100.0]]
[[scene.instance]]
blas = "quad"
mask = 4
transform = [[1.0, 0.0, 0.0, 10000.0], [0.0, 1.0, 0.0, -10000.0], [0.0, 0.0, 1.0, 10000.0]]
[[scene.instance]]
blas = "quad"
mask = 8
transform = [[1.0, 0.0, 0.0, 100000.0], [0.0, 1.0, 0.0, -100000.0], [0.0, 0.0, 1.0, 100000.0]]
[buffers.Out]
count = 16
*/
#include "../../samples/robust-offset/offset_ray.hlsli"

RWStructuredBuffer<uint> Out;
RaytracingAccelerationStructure scene;
struct Primary { uint scale; uint seed; };
struct Shadow { uint hit; };

static const float3 kNormal = float3(1, 2, 3) / sqrt(14.0);

uint hash(uint x) {
    x ^= x >> 16; x *= 0x7feb352d; x ^= x >> 15; x *= 0x846ca68b; x ^= x >> 16;
    return x;
}
float unit(inout uint s) { s = hash(s); return (s >> 8) * (1.0 / 16777216.0); }

[shader("raygeneration")]
void RG() {
    uint s = DispatchRaysIndex().y * 64 + DispatchRaysIndex().x;
    float offsets[4] = { 0.0, 100.0, 10000.0, 100000.0 };
    for (uint k = 0; k < 4; k++) {
        float3 t = float3(offsets[k], -offsets[k], offsets[k]);
        // A point inside the quad (|x|, |y| < 2 in the plane's parameterisation), seen from
        // the normal's side at a random slant.
        float a = unit(s) * 4 - 2, b = unit(s) * 4 - 2;
        // The quad lies in the plane x + 2y + 3z = 0.
        float3 onQuad = float3(a, b, -(a + 2 * b) / 3);
        float3 from = onQuad + kNormal * (2 + 3 * unit(s)) + float3(unit(s), unit(s), 0) - 0.5;
        RayDesc r = { t + from, 0.0, onQuad - from, 10.0 };
        Primary p = { k, s };
        TraceRay(scene, RAY_FLAG_NONE, 1u << k, 0, 1, 0, r, p);
        s = p.seed;
    }
}

uint shadow(float3 origin, float tmin, float3 dir, uint mask) {
    RayDesc r = { origin, tmin, dir, 1e30 };
    Shadow sh = { 1 };
    TraceRay(scene, RAY_FLAG_ACCEPT_FIRST_HIT_AND_END_SEARCH | RAY_FLAG_SKIP_CLOSEST_HIT_SHADER,
             mask, 0, 1, 1, r, sh);
    return sh.hit;
}

[shader("closesthit")]
void Hit(inout Primary p, BuiltInTriangleIntersectionAttributes attr) {
    float3 pos = WorldRayOrigin() + RayTCurrent() * WorldRayDirection();
    // Back toward the side the ray came from, at a random slant.
    uint s = p.seed;
    float3 l = normalize(kNormal + 0.9 * (float3(unit(s), unit(s), unit(s)) - 0.5));
    uint mask = 1u << p.scale;
    InterlockedOr(Out[4 * p.scale + 0], shadow(pos, 0.0, l, mask));
    InterlockedOr(Out[4 * p.scale + 1], shadow(pos, 1e-4, l, mask));
    InterlockedOr(Out[4 * p.scale + 2], shadow(OffsetRay(pos, kNormal), 0.0, l, mask));
    InterlockedAdd(Out[4 * p.scale + 3], 1);
}

[shader("miss")]
void Miss(inout Primary p) { }

[shader("miss")]
void ShadowMiss(inout Shadow sh) { sh.hit = 0; }
//@ expect-buffer: Out = 1 0 0 4096  1 0 0 4096  1 1 0 4096  1 1 0 4096
