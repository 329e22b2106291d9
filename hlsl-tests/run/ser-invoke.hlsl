//@ test: run
//@ dispatch: 6x1x1
//@ buffer: Out = 60
// dx::HitObject::Invoke runs the closest-hit or miss shader a hit object names, with the
// system values of the hit, and nothing for a NOP or an object from a RayQuery until
// SetShaderTableIndex gives it a record; HitObject::TraceRay runs any-hit shaders but no
// closest-hit or miss shader. The quad lies in z = 5 and every ray starts at (0.5, -0.25, 0)
// along +z (t = 5, triangle 1, barycentrics (0.375, 0.375)) or -z (a miss).
// Per thread, 10 values: the payload's shader id before and after Invoke, PrimitiveIndex,
// InstanceID, RayTCurrent and the barycentrics the shader saw, two extra values, any-hits.
//   x = 0: a hit on record 0 (CH_A = 10): extras GetShaderTableIndex 0, root constant 7.
//   x = 1: a miss with miss index 1 (Miss1 = 21, t = TMax 100): extra GetShaderTableIndex 1.
//   x = 2: a NOP: nothing runs; GetShaderTableIndex and LoadLocalRootTableConstant are 0.
//   x = 3: record 0 redirected to record 1 (CH_B = 11): extras 1 and root constant 9.
//   x = 4: from a RayQuery: the first Invoke runs nothing (extra 0), IsHit (extra 1); then
//          record 2 (CH_C = 12).
//   x = 5: record 2 traced: its any-hit runs once during HitObject::TraceRay (extra 1),
//          not again at Invoke (CH_C = 12).
/*@run
[pipeline]
hit_groups = [
    { closest_hit = "CH_A", local = { materialId = 7 } },
    { closest_hit = "CH_B", local = { materialId = 9 } },
    { closest_hit = "CH_C", any_hit = "AH" },
]
miss = ["Miss0", "Miss1"]
[[scene.blas]]
name = "quad"
[[scene.blas.geometry]]
opaque = false
positions = [[-1.0, -1.0, 5.0], [-1.0, 1.0, 5.0], [1.0, 1.0, 5.0], [1.0, -1.0, 5.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.instance]]
blas = "quad"
id = 42
*/
RaytracingAccelerationStructure scene;
RWStructuredBuffer<float> Out;
cbuffer Material : register(b0, space1) { uint materialId; };

struct P { uint shader; uint prim; uint id; float t; float2 bary; uint anyhits; };

void Hit(inout P p, uint shader, BuiltInTriangleIntersectionAttributes a) {
    p.shader = shader;
    p.prim = PrimitiveIndex();
    p.id = InstanceID();
    p.t = RayTCurrent();
    p.bary = a.barycentrics;
}

[shader("closesthit")]
void CH_A(inout P p, BuiltInTriangleIntersectionAttributes a) { Hit(p, 10, a); }
[shader("closesthit")]
void CH_B(inout P p, BuiltInTriangleIntersectionAttributes a) { Hit(p, 11, a); }
[shader("closesthit")]
void CH_C(inout P p, BuiltInTriangleIntersectionAttributes a) { Hit(p, 12, a); }
[shader("anyhit")]
void AH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.anyhits += 1; }
[shader("miss")]
void Miss0(inout P p) { p.shader = 20; p.t = RayTCurrent(); }
[shader("miss")]
void Miss1(inout P p) { p.shader = 21; p.t = RayTCurrent(); }

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r = { float3(0.5, -0.25, 0), 0, float3(0, 0, x == 1 ? -1 : 1), 100 };
    P p = (P)0;
    float before = 0, extra1 = 0, extra2 = 0;
    dx::HitObject h;
    if (x == 0 || x == 3) {
        h = dx::HitObject::TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
        if (x == 3) {
            h.SetShaderTableIndex(1);
        }
        extra1 = h.GetShaderTableIndex();
        extra2 = h.LoadLocalRootTableConstant(0);
    } else if (x == 1) {
        h = dx::HitObject::TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 1, r, p);
        extra1 = h.GetShaderTableIndex();
    } else if (x == 2) {
        extra1 = h.GetShaderTableIndex();
        extra2 = h.LoadLocalRootTableConstant(0);
    } else if (x == 4) {
        RayQuery<RAY_FLAG_FORCE_OPAQUE> q;
        q.TraceRayInline(scene, RAY_FLAG_NONE, 0xFF, r);
        q.Proceed();
        h = dx::HitObject::FromRayQuery(q);
        dx::HitObject::Invoke(h, p);
        extra1 = p.shader;
        extra2 = h.IsHit();
        h.SetShaderTableIndex(2);
    } else {
        h = dx::HitObject::TraceRay(scene, RAY_FLAG_NONE, 0xFF, 2, 1, 0, r, p);
        extra1 = p.anyhits;
    }
    before = p.shader;
    dx::HitObject::Invoke(h, p);
    float v[10] = { before, p.shader, p.prim, p.id, p.t, p.bary.x, p.bary.y, extra1, extra2, p.anyhits };
    for (uint i = 0; i < 10; i++) {
        Out[10 * x + i] = v[i];
    }
}
//@ expect-buffer: Out = 0 10 1 42 5 0.375 0.375 0 7 0
//@ expect-buffer: Out = 0 21 0 0 100 0 0 1 0 0
//@ expect-buffer: Out = 0 0 0 0 0 0 0 0 0 0
//@ expect-buffer: Out = 0 11 1 42 5 0.375 0.375 1 9 0
//@ expect-buffer: Out = 0 12 1 42 5 0.375 0.375 0 1 0
//@ expect-buffer: Out = 0 12 1 42 5 0.375 0.375 1 0 1
