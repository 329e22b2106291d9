//@ test: run
//@ size: 3x1
// Heatmaps (`--heatmap`) over one non-opaque quad (two triangles, one CWBVH node): pixel 0's
// ray crosses the quad off its diagonal, so it visits the one node, tests both triangles
// (each one's box is the whole quad) and runs the any-hit shader exactly once; pixel 1's ray
// misses the instance's box, so it visits nothing; pixel 2's closest-hit shader traces a
// second ray back through the quad: depth 2, and everything twice.
/*@run
[pipeline]
max_recursion_depth = 2
hit_groups = [{ closest_hit = "CH", any_hit = "AH" }]
[[scene.blas]]
name = "quad"
[[scene.blas.geometry]]
opaque = false
positions = [[-1.0, -1.0, 5.0], [-1.0, 1.0, 5.0], [1.0, 1.0, 5.0], [1.0, -1.0, 5.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.instance]]
blas = "quad"
*/
RaytracingAccelerationStructure scene;
RWTexture2D<float4> outTex;

struct P { float hits; uint again; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r = { float3(x == 1 ? 5 : 0.5, -0.25, 0), 0, float3(0, 0, 1), 100 };
    P p = { 0, x == 2 ? 1u : 0u };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = float4(p.hits, 0, 0, 1);
}

[shader("anyhit")]
void AH(inout P p, BuiltInTriangleIntersectionAttributes a) {}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) {
    p.hits += 1;
    if (p.again != 0) {
        RayDesc r = { float3(0.5, -0.25, 10), 0, float3(0, 0, -1), 100 };
        P q = { 0, 0 };
        TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, q);
        p.hits += q.hits;
    }
}

[shader("miss")]
void Miss(inout P p) {}
//@ expect-pixel: 0 0 = 1 0 0 1
//@ expect-pixel: 1 0 = 0 0 0 1
//@ expect-pixel: 2 0 = 2 0 0 1
//@ expect-heat: anyhit 0 0 = 1
//@ expect-heat: nodes 0 0 = 1
//@ expect-heat: triangles 0 0 = 2
//@ expect-heat: depth 0 0 = 1
//@ expect-heat: anyhit 1 0 = 0
//@ expect-heat: nodes 1 0 = 0
//@ expect-heat: triangles 1 0 = 0
//@ expect-heat: depth 1 0 = 1
//@ expect-heat: anyhit 2 0 = 2
//@ expect-heat: nodes 2 0 = 2
//@ expect-heat: triangles 2 0 = 4
//@ expect-heat: depth 2 0 = 2
//@ expect-heat: time 2 0 > 0
