//@ test: run
//@ size: 4x1
// Shader-table index parameters keep only their defined bits (fact sheet §4): 4 bits of
// RayContributionToHitGroupIndex, 16 of MissShaderIndex, 24 of
// InstanceContributionToHitGroupIndex.
// 0: RayContribution 0x11 → 1 → hit group 1; 1: MissShaderIndex 0x10001 → miss shader 1;
// 2: instance 1 has contribution 0x1000000 + 1 → hit group 1; 3: the ray hits geometry 1 of
// instance 2 with MultiplierForGeometryContributionToHitGroupIndex 0x11 → 1, so the index is
// 0 + 1 × 1 = hit group 1 (unmasked, 17 would be out of range).
/*@run
[pipeline]
hit_groups = [{ closest_hit = "CH0" }, { closest_hit = "CH1" }]
miss = ["Miss0", "Miss1"]
[[scene.blas]]
name = "quad"
[[scene.blas.geometry]]
opaque = true
positions = [[-1.0, -1.0, 2.0], [-1.0, 1.0, 2.0], [1.0, 1.0, 2.0], [1.0, -1.0, 2.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.instance]]
blas = "quad"
mask = 1
[[scene.instance]]
blas = "quad"
mask = 2
contribution = 16777217
[[scene.blas]]
name = "two"
[[scene.blas.geometry]]
opaque = true
positions = [[5.0, 5.0, 2.0], [5.0, 6.0, 2.0], [6.0, 6.0, 2.0]]
indices = [[0, 1, 2]]
[[scene.blas.geometry]]
opaque = true
positions = [[-1.0, -1.0, 2.0], [-1.0, 1.0, 2.0], [1.0, 1.0, 2.0], [1.0, -1.0, 2.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.instance]]
blas = "two"
mask = 4
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float which; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r = { float3(0.25, -0.5, 0), 0.0, float3(0, 0, x == 1 ? -1 : 1), 100.0 };
    P p = { -1 };
    uint mask = x == 3 ? 4 : (x == 2 ? 2 : 1);
    TraceRay(scene, RAY_FLAG_NONE, mask, x == 0 ? 0x11 : 0, x == 3 ? 0x11 : 0x10, x == 1 ? 0x10001 : 0, r, p);
    outTex[DispatchRaysIndex().xy] = float4(p.which, 0, 0, 1);
}

[shader("closesthit")]
void CH0(inout P p, BuiltInTriangleIntersectionAttributes a) { p.which = 10; }
[shader("closesthit")]
void CH1(inout P p, BuiltInTriangleIntersectionAttributes a) { p.which = 11; }
[shader("miss")]
void Miss0(inout P p) { p.which = 20; }
[shader("miss")]
void Miss1(inout P p) { p.which = 21; }
//@ expect-pixel: 0 0 = 11 0 0 1
//@ expect-pixel: 1 0 = 21 0 0 1
//@ expect-pixel: 2 0 = 11 0 0 1
//@ expect-pixel: 3 0 = 11 0 0 1
