//@ test: run
//@ size: 2x1
// A run-file geometry without `indices`: consecutive position triples are the triangles, so
// PrimitiveIndex counts them in order.
/*@run
[pipeline]
hit_groups = [{ closest_hit = "CH" }]
[[scene.blas]]
name = "two"
[[scene.blas.geometry]]
opaque = true
positions = [[-1.0, -1.0, 2.0], [-1.0, 1.0, 2.0], [1.0, 1.0, 2.0],
             [-1.0, -1.0, 3.0], [1.0, 1.0, 3.0], [1.0, -1.0, 3.0]]
[[scene.instance]]
blas = "two"
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float4 v; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    float2 at = x == 0 ? float2(-0.5, 0.5) : float2(0.5, -0.5);
    RayDesc r = { float3(at, 0), 0.0, float3(0, 0, 1), 100.0 };
    P p = { float4(-1, -1, -1, -1) };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = p.v;
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) {
    p.v = float4(RayTCurrent(), PrimitiveIndex(), 0, 1);
}

[shader("miss")]
void Miss(inout P p) { p.v = 0; }
//@ expect-pixel: 0 0 = 2 0 0 1
//@ expect-pixel: 1 0 = 3 1 0 1
