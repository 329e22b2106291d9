//@ test: run
//@ size: 1x1
// A triangle hit group (no intersection shader) whose closest-hit shader takes something other
// than BuiltInTriangleIntersectionAttributes is a pipeline error, as DXR rejects the state object;
// it would otherwise read garbage beyond the barycentrics.
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float4 c; };
struct Wide { float4 v; };

[shader("raygeneration")]
void RG() {
    RayDesc r = { float3(0, 0, -3), 0.0, float3(0, 0, 1), 100.0 };
    P p = { float4(0, 0, 0, 0) };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = p.c;
}

[shader("closesthit")]
void CH(inout P p, Wide a) { p.c = a.v; }
//@ expect-run-error: `CH` takes `Wide` (16 bytes), but a triangle hit group (no intersection shader) passes BuiltInTriangleIntersectionAttributes (8 bytes)
