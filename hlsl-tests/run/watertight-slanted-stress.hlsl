//@ test: run
//@ dispatch: 128x64x1
// Exactly one hit per crossing, through the whole pipeline: 8192 threads each aim two slanted
// rays exactly at a vertex or an edge midpoint of the embedded octahedron (non-opaque; the
// any-hit shader counts candidates and ignores them), from outside (within the cone of
// directions whose line goes through the solid: 2 crossings) or from inside (1 crossing).
// The second ray goes to a mirrored copy (instance transform x → 10 − x): mirroring changes
// neither the count nor the owner rule. Out[0] counts rays with the right count, Out[1] rays
// with fewer (a crack), Out[2] rays with more (a double hit).
/*@run
[pipeline]
hit_groups = [{ any_hit = "Count" }]
[[scene.blas]]
name = "o"
[[scene.blas.geometry]]
default = true
[[scene.instance]]
blas = "o"
mask = 1
[[scene.instance]]
blas = "o"
mask = 2
transform = [[-1.0, 0.0, 0.0, 10.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]]
[buffers.Out]
count = 3
*/
RWStructuredBuffer<uint> Out;
RaytracingAccelerationStructure scene;
struct P { uint n; };

uint hash(uint x) {
    x ^= x >> 16; x *= 0x7feb352d; x ^= x >> 15; x *= 0x846ca68b; x ^= x >> 16;
    return x;
}
float unit(inout uint s) { s = hash(s); return (s >> 8) * (1.0 / 16777216.0); }

uint crossings(float3 o, float3 d, uint mask) {
    RayDesc r = { o, 0.0, d, 1e30 };
    P p = { 0 };
    TraceRay(scene, RAY_FLAG_NONE, mask, 0, 1, 0, r, p);
    return p.n;
}

void tally(uint got, uint want) {
    InterlockedAdd(Out[got == want ? 0 : (got < want ? 1 : 2)], 1);
}

[shader("raygeneration")]
void RG() {
    uint s = DispatchRaysIndex().y * 128 + DispatchRaysIndex().x;
    uint k = hash(s) % 18;
    // Targets: the 6 vertices, then the 12 edge midpoints (exact in f32).
    float3 axes[6] = { float3(1, 0, 0), float3(-1, 0, 0), float3(0, 1, 0), float3(0, -1, 0),
                       float3(0, 0, 1), float3(0, 0, -1) };
    float3 target, outward, side1, side2;
    if (k < 6) {
        target = axes[k];
        outward = target;
        side1 = axes[(k + 2) % 6];
        side2 = axes[(k + 4) % 6];
    } else {
        uint e = k - 6;
        float3 a = axes[e / 4 * 2];
        float3 b = axes[(e / 4 * 2 + 2 + e % 2 * 2) % 6] * ((e / 2) % 2 == 0 ? 1 : -1);
        a *= (e % 2 == 0) ? 1 : -1;
        target = (a + b) * 0.5;
        outward = a + b;
        side1 = a - b;
        side2 = cross(a, b);
    }
    float3 origin;
    uint want;
    if (unit(s) < 0.25) {
        // Inside: |x| + |y| + |z| < 0.5.
        origin = (float3(unit(s), unit(s), unit(s)) - 0.5) * 0.3;
        want = 1;
    } else {
        float dist = 0.5 + 4 * unit(s);
        // Offsets within the cone that keeps the line inside the solid past the target.
        origin = target + dist * outward + dist * 0.45 * (unit(s) - 0.5) * side1
               + dist * 0.45 * (unit(s) - 0.5) * side2;
        want = 2;
    }
    float3 dir = target - origin;
    tally(crossings(origin, dir, 1), want);
    // The same ray in the mirrored instance's world space: x → 10 − x.
    float3 mo = float3(10 - origin.x, origin.y, origin.z);
    float3 md = float3(-dir.x, dir.y, dir.z);
    tally(crossings(mo, md, 2), want);
}

[shader("anyhit")]
void Count(inout P p, BuiltInTriangleIntersectionAttributes a) { p.n++; IgnoreHit(); }

[shader("miss")]
void Miss(inout P p) { }
//@ expect-buffer: Out = 16384 0 0
