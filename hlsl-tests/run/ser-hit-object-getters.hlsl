//@ test: run
//@ dispatch: 4x1x1
// Every dx::HitObject getter on a hit, a traced miss, a NOP (declared, never assigned) and a
// miss made with MakeMiss (spec/pipeline.md, "Shader execution reordering"). The hit is on
// geometry 1 of instance 1 (InstanceID 42, contribution 1, transform: scale 2, then z + 1):
// hit group 0 + 1 × 1 + 1 = 2. The quad's object plane z = 5 is world z = 11; the ray
// (0.5, -0.25, 0) + t (0, 0, 2) meets it at t = 5.5, at object point (0.25, -0.125, 5): on
// triangle 1 (vertices 0, 2, 3), barycentrics (0.4375, 0.1875), clockwise from the ray, so
// front-facing (HitKind 254).
/*@run
[pipeline]
hit_groups = [{ closest_hit = "CH" }, { closest_hit = "CH" }, { closest_hit = "CH" }]
miss = ["Miss", "Miss"]
[[scene.blas]]
name = "far"
[[scene.blas.geometry]]
positions = [[50.0, 0.0, 5.0], [51.0, 0.0, 5.0], [50.0, 1.0, 5.0]]
indices = [[0, 1, 2]]
[[scene.blas]]
name = "quad"
[[scene.blas.geometry]]
positions = [[50.0, 0.0, 5.0], [51.0, 0.0, 5.0], [50.0, 1.0, 5.0]]
indices = [[0, 1, 2]]
[[scene.blas.geometry]]
positions = [[-1.0, -1.0, 5.0], [-1.0, 1.0, 5.0], [1.0, 1.0, 5.0], [1.0, -1.0, 5.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.instance]]
blas = "far"
id = 3
[[scene.instance]]
blas = "quad"
id = 42
contribution = 1
transform = [[2.0, 0.0, 0.0, 0.0], [0.0, 2.0, 0.0, 0.0], [0.0, 0.0, 2.0, 1.0]]
*/
RaytracingAccelerationStructure scene;
RWStructuredBuffer<float> Out;
//@ buffer: Out = 176

struct P { float v; };

void Write(uint base, dx::HitObject h) {
    Out[base + 0] = h.IsHit();
    Out[base + 1] = h.IsMiss();
    Out[base + 2] = h.IsNop();
    Out[base + 3] = h.GetRayFlags();
    Out[base + 4] = h.GetRayTMin();
    Out[base + 5] = h.GetRayTCurrent();
    float3 v[4] = { h.GetWorldRayOrigin(), h.GetWorldRayDirection(),
                    h.GetObjectRayOrigin(), h.GetObjectRayDirection() };
    for (uint i = 0; i < 4; i++) {
        Out[base + 6 + 3 * i] = v[i].x;
        Out[base + 7 + 3 * i] = v[i].y;
        Out[base + 8 + 3 * i] = v[i].z;
    }
    Out[base + 18] = h.GetInstanceIndex();
    Out[base + 19] = h.GetInstanceID();
    Out[base + 20] = h.GetGeometryIndex();
    Out[base + 21] = h.GetPrimitiveIndex();
    Out[base + 22] = h.GetHitKind();
    Out[base + 23] = h.GetShaderTableIndex();
    float3x4 o2w = h.GetObjectToWorld3x4();
    for (uint r = 0; r < 3; r++) {
        for (uint c = 0; c < 4; c++) {
            Out[base + 24 + 4 * r + c] = o2w[r][c];
        }
    }
    float4x3 w2o = h.GetWorldToObject4x3();
    Out[base + 36] = w2o[3].x;
    Out[base + 37] = w2o[3].y;
    Out[base + 38] = w2o[3].z;
    BuiltInTriangleIntersectionAttributes a;
    h.GetAttributes(a);
    Out[base + 39] = a.barycentrics.x;
    Out[base + 40] = a.barycentrics.y;
    BuiltInTriangleIntersectionAttributes b = h.GetAttributes<BuiltInTriangleIntersectionAttributes>();
    Out[base + 41] = b.barycentrics.x;
    Out[base + 42] = b.barycentrics.y;
    float3x4 o2w2 = transpose(h.GetObjectToWorld4x3());
    float3x4 w2o2 = h.GetWorldToObject3x4();
    float3x4 w2o3 = transpose(w2o);
    bool same = true;
    for (uint k = 0; k < 3; k++) {
        same = same && all(o2w2[k] == o2w[k]) && all(w2o3[k] == w2o2[k]);
    }
    Out[base + 43] = same;
}

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    P p = { 0 };
    RayDesc r = { float3(0.5, -0.25, 0), 0.25, float3(0, 0, x == 1 ? -2 : 2), 100 };
    dx::HitObject h;
    if (x == 0) {
        h = dx::HitObject::TraceRay(scene, RAY_FLAG_FORCE_OPAQUE, 0xFF, 0, 1, 0, r, p);
    } else if (x == 1) {
        h = dx::HitObject::TraceRay(scene, RAY_FLAG_SKIP_PROCEDURAL_PRIMITIVES, 0xFF, 0, 1, 1, r, p);
    } else if (x == 2) {
        // A NOP ignores a shader table index.
        h.SetShaderTableIndex(5);
    } else if (x == 3) {
        h = dx::HitObject::MakeMiss(RAY_FLAG_CULL_OPAQUE, 1, r);
    }
    Write(44 * x, h);
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.v = 1; }

[shader("miss")]
void Miss(inout P p) { p.v = 2; }
//@ expect-buffer: Out = 1 0 0 1 0.25 5.5 0.5 -0.25 0 0 0 2 0.25 -0.125 -0.5 0 0 1 1 42 1 1 254 2 ~1e-5
//@ expect-buffer: Out = 2 0 0 0 0 2 0 0 0 0 2 1 0 0 -0.5
//@ expect-buffer: Out = 0.4375 0.1875 0.4375 0.1875 ~1e-6
//@ expect-buffer: Out = 1
//@ expect-buffer: Out = 0 1 0 512 0.25 100 0.5 -0.25 0 0 0 -2 0.5 -0.25 0 0 0 -2 0 0 0 0 0 1
//@ expect-buffer: Out = 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 0 0 0 0 1
//@ expect-buffer: Out = 0 0 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0
//@ expect-buffer: Out = 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 0 0 0 0 1
//@ expect-buffer: Out = 0 1 0 64 0.25 100 0.5 -0.25 0 0 0 2 0.5 -0.25 0 0 0 2 0 0 0 0 0 1
//@ expect-buffer: Out = 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 0 0 0 0 1
