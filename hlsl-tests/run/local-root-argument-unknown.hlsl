//@ test: run
//@ size: 1x1
// A shader record constant that names no constant-buffer field is a pipeline error naming it.
/*@run
[pipeline]
hit_groups = [{ closest_hit = "CH", local = { tnit = [1.0, 0.0, 0.0] } }]
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
cbuffer Material { float3 tint; };
struct P { float4 c; };

[shader("raygeneration")]
void RG() {
    RayDesc r = { float3(0, 0, -3), 0.0, float3(0, 0, 1), 100.0 };
    P p = { float4(0, 0, 0, 0) };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = p.c;
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.c = float4(tint, 1); }
//@ expect-run-error: local root argument `tnit` is not a field of any constant buffer the shaders declare
