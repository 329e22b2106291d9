//@ test: run
//@ size: 48x48
// RayQuery reproduces TraceRay on the same scene: an opaque octahedron, an alpha-tested
// non-opaque one in front of it (any-hit ignores stripes of barycentric u), a mirrored
// non-opaque one without any-hit, and a sphere as a procedural box. Each pixel traces the same
// ray both ways (the RayQuery loop applies the same alpha test and sphere intersection) and
// counts pixels where t, instance, primitive, facing or barycentrics differ. Expected: no
// mismatch, and both hits and misses occur.
/*@run
[pipeline]
max_recursion_depth = 1
hit_groups = [
    { closest_hit = "CH" },
    { closest_hit = "CH", any_hit = "Alpha" },
    { closest_hit = "SphereCH", intersection = "SphereIS" },
]
[buffers.Stats]
count = 4
[[scene.blas]]
name = "solid"
[[scene.blas.geometry]]
default = true
opaque = true
[[scene.blas]]
name = "glass"
[[scene.blas.geometry]]
default = true
[[scene.blas]]
name = "ball"
[[scene.blas.geometry]]
aabbs = [[-0.5, -0.5, -0.5, 0.5, 0.5, 0.5]]
[[scene.instance]]
blas = "solid"
[[scene.instance]]
blas = "glass"
transform = [[0.8, 0.0, 0.0, 0.6], [0.0, 0.8, 0.0, 0.2], [0.0, 0.0, 0.8, -1.0]]
contribution = 1
[[scene.instance]]
blas = "glass"
transform = [[-0.5, 0.0, 0.0, -0.9], [0.0, 0.5, 0.0, 0.9], [0.0, 0.0, 0.5, -0.5]]
[[scene.instance]]
blas = "ball"
transform = [[1.0, 0.0, 0.0, -0.6], [0.0, 1.0, 0.0, -1.0], [0.0, 0.0, 1.0, -0.8]]
contribution = 2
*/
RWTexture2D<float4> outTex;
RWStructuredBuffer<uint> Stats;
RaytracingAccelerationStructure scene;

struct P { float t; uint instance; uint prim; uint kind; float2 bary; };
struct SphereAttr { float3 n; };

bool Transparent(float2 bary) { return frac(bary.x * 6.0) < 0.5; }

// The nearer root of |o + t d|² = 0.25 (a sphere of radius 0.5 at the box centre), or -1.
float SphereT(float3 o, float3 d) {
    float a = dot(d, d);
    float b = dot(o, d);
    float c = dot(o, o) - 0.25;
    float disc = b * b - a * c;
    if (disc < 0) return -1;
    return (-b - sqrt(disc)) / a;
}

[shader("raygeneration")]
void RG() {
    uint2 px = DispatchRaysIndex().xy;
    float2 ndc = (px + 0.5) / DispatchRaysDimensions().xy * 2.0 - 1.0;
    RayDesc r;
    r.Origin = float3(0, 0, -4);
    r.Direction = float3(ndc.x * 0.5, -ndc.y * 0.5, 1);
    r.TMin = 0.01;
    r.TMax = 100;

    P p = { -1, 0, 0, 0, float2(0, 0) };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 0, 0, r, p);

    RayQuery<RAY_FLAG_NONE> q;
    q.TraceRayInline(scene, RAY_FLAG_NONE, 0xFF, r);
    while (q.Proceed()) {
        if (q.CandidateType() == CANDIDATE_NON_OPAQUE_TRIANGLE) {
            // Only instance 1 has the alpha-testing any-hit shader.
            if (q.CandidateInstanceIndex() != 1 || !Transparent(q.CandidateTriangleBarycentrics()))
                q.CommitNonOpaqueTriangleHit();
        } else {
            float t = SphereT(q.CandidateObjectRayOrigin(), q.CandidateObjectRayDirection());
            if (t >= q.RayTMin() && t <= q.CommittedRayT())
                q.CommitProceduralPrimitiveHit(t);
        }
    }
    P s = { -1, 0, 0, 0, float2(0, 0) };
    uint status = q.CommittedStatus();
    if (status != COMMITTED_NOTHING) {
        s.t = q.CommittedRayT();
        s.instance = q.CommittedInstanceIndex();
        s.prim = q.CommittedPrimitiveIndex();
    }
    if (status == COMMITTED_TRIANGLE_HIT) {
        s.kind = q.CommittedTriangleFrontFace() ? HIT_KIND_TRIANGLE_FRONT_FACE : HIT_KIND_TRIANGLE_BACK_FACE;
        s.bary = q.CommittedTriangleBarycentrics();
    }
    bool same = p.t == s.t && p.instance == s.instance && p.prim == s.prim && p.kind == s.kind
        && all(p.bary == s.bary);
    if (!same) InterlockedAdd(Stats[0], 1);
    InterlockedMax(Stats[1], p.t >= 0 ? 1 : 0);
    InterlockedMax(Stats[2], p.t < 0 ? 1 : 0);
    InterlockedMax(Stats[3], p.instance == 3 ? 1 : 0);
    outTex[px] = float4(p.t, s.t, p.instance, s.instance);
}

[shader("anyhit")]
void Alpha(inout P p, BuiltInTriangleIntersectionAttributes a) {
    if (Transparent(a.barycentrics)) IgnoreHit();
}

[shader("intersection")]
void SphereIS() {
    float t = SphereT(ObjectRayOrigin(), ObjectRayDirection());
    SphereAttr a = { float3(0, 0, 0) };
    if (t >= RayTMin()) ReportHit(t, 0, a);
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) {
    p.t = RayTCurrent();
    p.instance = InstanceIndex();
    p.prim = PrimitiveIndex();
    p.kind = HitKind();
    p.bary = a.barycentrics;
}

[shader("closesthit")]
void SphereCH(inout P p, SphereAttr a) {
    p.t = RayTCurrent();
    p.instance = InstanceIndex();
    p.prim = PrimitiveIndex();
    p.kind = HitKind();
}

[shader("miss")]
void Miss(inout P p) { p.t = -1; }
//@ expect-buffer: Stats = 0 1 1 1
