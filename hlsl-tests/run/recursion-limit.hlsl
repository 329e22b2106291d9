//@ test: run
//@ size: 4x4
// A closest-hit shader that traces again, in a pipeline whose MaxTraceRecursionDepth is 1 (the
// default when there is no run file): the dispatch stops with an error naming the shader, and
// never overflows the host stack.
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float3 c; };

[shader("raygeneration")]
void RG() {
    RayDesc r;
    r.Origin = float3(0, 0, -3);
    r.Direction = float3(0, 0, 1);
    r.TMin = 0;
    r.TMax = 100;
    P p = { float3(0, 0, 0) };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = float4(p.c, 1);
}

[shader("miss")]
void Miss(inout P p) { p.c = float3(0, 0, 1); }

[shader("closesthit")]
void Hit(inout P p, BuiltInTriangleIntersectionAttributes a) {
    RayDesc r;
    r.Origin = WorldRayOrigin();
    r.Direction = WorldRayDirection();
    r.TMin = 0;
    r.TMax = 100;
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
}
//@ expect-run-error: shader fault at DispatchRaysIndex (0, 0, 0): TraceRay from closesthit shader `Hit` at recursion depth 1 exceeds the pipeline's MaxTraceRecursionDepth of 1
