//@ test: run
//@ size: 4x1
//@ trace: 0,0
// Intersection shaders, callable shaders and shader-table indexing: a BLAS with two geometries
// (a triangle quad, GeometryIndex 0, and a box around a unit sphere, GeometryIndex 1) under an
// instance scaled by 2 and moved to z = 10, with InstanceContributionToHitGroupIndex 1 and
// MultiplierForGeometryContributionToHitGroupIndex 1: the quad uses hit group 1, the sphere
// hit group 2. The sphere's intersection shader works in object space and reports its hit
// with custom attributes; the closest-hit shader reads them and calls a callable shader.
/*@run
[pipeline]
max_recursion_depth = 1
callables = ["Double"]
hit_groups = [
    { closest_hit = "Unused" },
    { closest_hit = "QuadHit" },
    { closest_hit = "SphereHit", intersection = "SphereIS" },
]
[[scene.blas]]
name = "mixed"
[[scene.blas.geometry]]
positions = [[-4.0, -1.0, 1.0], [-4.0, 1.0, 1.0], [-2.0, 1.0, 1.0], [-2.0, -1.0, 1.0]]
indices = [[0, 1, 2], [0, 2, 3]]
opaque = true
[[scene.blas.geometry]]
aabbs = [[-1.0, -1.0, -1.0, 1.0, 1.0, 1.0]]
[[scene.instance]]
blas = "mixed"
transform = [[2.0, 0.0, 0.0, 0.0], [0.0, 2.0, 0.0, 0.0], [0.0, 0.0, 2.0, 10.0]]
contribution = 1
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float4 v; };
struct SphereAttr { float3 normal; };
struct Param { float x; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    // 0: the sphere's centre; 1: the quad (world x = -6); 2: beside everything; 3: object x = 0.5,
    // where the sphere's surface is at object z = -sqrt(0.75).
    float ox = x == 0 ? 0.0 : (x == 1 ? -6.0 : (x == 2 ? 5.0 : 1.0));
    RayDesc r = { float3(ox, 0, 0), 0.0, float3(0, 0, 1), 100.0 };
    P p = { float4(-1, -1, -1, -1) };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = p.v;
}

[shader("intersection")]
void SphereIS() {
    // Unit sphere at the object-space origin; the object ray is not normalized.
    float3 o = ObjectRayOrigin();
    float3 d = ObjectRayDirection();
    float a = dot(d, d);
    float b = dot(o, d);
    float c = dot(o, o) - 1;
    float disc = b * b - a * c;
    if (disc >= 0) {
        float t = (-b - sqrt(disc)) / a;
        SphereAttr attr;
        attr.normal = normalize(o + t * d);
        ReportHit(t, 5, attr);
    }
}

[shader("closesthit")]
void SphereHit(inout P p, SphereAttr attr) {
    Param q = { RayTCurrent() };
    CallShader(0, q);
    p.v = float4(q.x, attr.normal.z, HitKind(), GeometryIndex());
}

[shader("closesthit")]
void QuadHit(inout P p, BuiltInTriangleIntersectionAttributes a) {
    p.v = float4(RayTCurrent(), PrimitiveIndex(), HitKind(), GeometryIndex());
}

[shader("closesthit")]
void Unused(inout P p, BuiltInTriangleIntersectionAttributes a) { p.v = 99; }

[shader("callable")]
void Double(inout Param q) { q.x *= 2; }

[shader("miss")]
void Miss(inout P p) { p.v = float4(0, 0, 0, 0); }
//@ expect-pixel: 0 0 = 16 -1 5 1 ~1e-5
// Pixel 1's ray passes exactly through the quad's shared diagonal (object (-3, 0)): the tie
// rule (spec/precision.md) gives it to exactly one triangle, primitive 1.
//@ expect-pixel: 1 0 = 12 1 254 0 ~1e-5
//@ expect-pixel: 2 0 = 0 0 0 0
//@ expect-pixel: 3 0 = 16.535898 -0.8660254 5 1 ~1e-4
// The pipeline trace of pixel 0 (`--trace 0,0`): the sphere's ReportHit, its closest-hit shader and the CallShader it makes.
//@ expect-print: [0, 0, 0] trace: TraceRay from raygeneration `RG` (depth 1): origin (0, 0, 0) direction (0, 0, 1) t [0, 100] flags 0x0 mask 0xff hit groups 0 + 1×geometry + instance, miss 0
//@ expect-print: [0, 0, 0] trace:   candidate: instance 0 geometry 1 primitive 0: procedural box: non-opaque, hit group 2
//@ expect-print: [0, 0, 0] trace:     intersection `SphereIS`
//@ expect-print: [0, 0, 0] trace:     ReportHit(t=8, kind 5)
//@ expect-print: [0, 0, 0] trace:   closest hit: instance 0 geometry 1 primitive 0 t=8 hit kind 5 hit group 2
//@ expect-print: [0, 0, 0] trace:   closesthit `SphereHit` (record 2)
//@ expect-print: [0, 0, 0] trace:   CallShader(0) from `SphereHit`: callable `Double`
//@ expect-print: [0, 0, 0] trace:   payload after closesthit: 16 (0x41800000), -1 (0xbf800000), 5 (0x40a00000), 1 (0x3f800000)
