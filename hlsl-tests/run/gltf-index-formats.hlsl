//@ test: run
//@ size: 6x1
// Index formats real scenes use: the same quad as 16-bit indices (node 0, x = 0), 8-bit indices
// (node 1, x = 3) and non-indexed triangles (node 2, x = 6), each at z = 5. Pixel 2k traces
// through the first triangle of node k, pixel 2k + 1 through the second; the closest-hit shader
// reports t, InstanceID, PrimitiveIndex and the barycentric u (0.5 and 0.25 at those points).
/*@run
[scene]
file = "scenes/index-formats.gltf"
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float4 v; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    // (-0.5, 0.5) lies in triangle 0 (above the diagonal), (0.5, -0.5) in triangle 1.
    float2 at = (x % 2 == 0) ? float2(-0.5, 0.5) : float2(0.5, -0.5);
    RayDesc r = { float3(at.x + 3 * (x / 2), at.y, 0), 0.0, float3(0, 0, 1), 100.0 };
    P p = { float4(-1, -1, -1, -1) };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = p.v;
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) {
    p.v = float4(RayTCurrent(), InstanceID(), PrimitiveIndex(), a.barycentrics.x);
}

[shader("miss")]
void Miss(inout P p) { p.v = 0; }
//@ expect-pixel: 0 0 = 5 0 0 0.5
//@ expect-pixel: 1 0 = 5 0 1 0.25
//@ expect-pixel: 2 0 = 5 1 0 0.5
//@ expect-pixel: 3 0 = 5 1 1 0.25
//@ expect-pixel: 4 0 = 5 2 0 0.5
//@ expect-pixel: 5 0 = 5 2 1 0.25
