//@ test: run
//@ size: 1x1
// One level past MaxTraceRecursionDepth 31: the TraceRay from the 31st nested closest-hit
// stops the dispatch with an error naming the shader and the depth.
/*@run
[pipeline]
max_recursion_depth = 31
hit_groups = [{ closest_hit = "CH" }]
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { uint level; };

void Trace(inout P p) {
    RayDesc r = { float3(0, 0, -3), 0.0, float3(0, 0, 1), 100.0 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
}

[shader("raygeneration")]
void RG() {
    P p = { 0 };
    Trace(p);
    outTex[DispatchRaysIndex().xy] = float4(p.level, 0, 0, 1);
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) {
    p.level++;
    if (p.level < 32) Trace(p);
}

[shader("miss")]
void Miss(inout P p) { }
//@ expect-run-error: TraceRay from closesthit shader `CH` at recursion depth 31 exceeds the pipeline's MaxTraceRecursionDepth of 31
