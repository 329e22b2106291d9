//@ test: run
//@ size: 3x1
// Local root arguments (fact sheet §10): two hit group records share one closest-hit shader
// and differ only in the constants of their shader records. `Material` is local to the records
// that set it; the miss shader, with no record constants, reads the global binding ([cbuffer]).
// Pixel 0 hits instance 0 (record 0), pixel 1 instance 1 (record 1, through its
// InstanceContributionToHitGroupIndex), pixel 2 misses.
/*@run
[pipeline]
hit_groups = [
    { closest_hit = "CH", local = { tint = [1.0, 0.0, 0.0], materialId = 7 } },
    { closest_hit = "CH", local = { tint = [0.0, 0.5, 0.0], materialId = 9 } },
]
[cbuffer]
tint = [0.0, 0.0, 0.25]
materialId = 3
[[scene.blas]]
name = "quad"
[[scene.blas.geometry]]
opaque = true
positions = [[-1.0, -1.0, 1.0], [-1.0, 1.0, 1.0], [1.0, 1.0, 1.0], [1.0, -1.0, 1.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.instance]]
blas = "quad"
mask = 1
[[scene.instance]]
blas = "quad"
mask = 2
contribution = 1
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
cbuffer Material : register(b0, space1) { float3 tint; uint materialId; };
struct P { float4 c; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r = { float3(0, 0, 0), 0.0, float3(0, 0, x == 2 ? -1 : 1), 100.0 };
    P p = { float4(0, 0, 0, 0) };
    TraceRay(scene, RAY_FLAG_NONE, x == 1 ? 2 : 1, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = p.c;
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.c = float4(tint, materialId); }

[shader("miss")]
void Miss(inout P p) { p.c = float4(tint, materialId); }
//@ expect-pixel: 0 0 = 1 0 0 7
//@ expect-pixel: 1 0 = 0 0.5 0 9
//@ expect-pixel: 2 0 = 0 0 0.25 3
