//@ test: run
//@ size: 1x1
// MaxTraceRecursionDepth 31 (the DXR maximum): the closest-hit shader traces again until 31
// closest-hit invocations are nested, the deepest at TraceRay depth 31, with a 64-byte payload.
/*@run
[pipeline]
max_recursion_depth = 31
hit_groups = [{ closest_hit = "CH" }]
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { uint level; uint deepest; float pad[14]; };

void Trace(inout P p) {
    RayDesc r = { float3(0, 0, -3), 0.0, float3(0, 0, 1), 100.0 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
}

[shader("raygeneration")]
void RG() {
    P p = (P)0;
    Trace(p);
    outTex[DispatchRaysIndex().xy] = float4(p.level, p.deepest, p.pad[13], 1);
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) {
    p.level++;
    p.deepest = max(p.deepest, p.level);
    p.pad[13] += 0.5;
    if (p.level < 31) Trace(p);
}

[shader("miss")]
void Miss(inout P p) { }
//@ expect-pixel: 0 0 = 31 31 15.5 1
