//@ test: run
//@ dispatch: 1x1x1
//@ buffer: Out = 1
// dx::HitObject::Invoke counts toward the recursion limit as TraceRay does: with
// MaxTraceRecursionDepth 1, a closest-hit shader (at depth 1) that invokes a miss object it
// made is stopped with an error naming the call and the limit.
/*@run
[pipeline]
max_recursion_depth = 1
hit_groups = [{ closest_hit = "CH" }]
miss = ["Miss"]
[[scene.blas]]
name = "tri"
[[scene.blas.geometry]]
positions = [[-1.0, -1.0, 5.0], [0.0, 1.0, 5.0], [1.0, -1.0, 5.0]]
indices = [[0, 1, 2]]
[[scene.instance]]
blas = "tri"
*/
RaytracingAccelerationStructure scene;
RWStructuredBuffer<uint> Out;
struct P { uint v; };

[shader("raygeneration")]
void RG() {
    RayDesc r = { float3(0, 0, 0), 0, float3(0, 0, 1), 100 };
    P p = { 0 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    Out[0] = p.v;
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) {
    RayDesc r = { float3(0, 0, 0), 0, float3(0, 0, -1), 100 };
    dx::HitObject m = dx::HitObject::MakeMiss(RAY_FLAG_NONE, 0, r);
    dx::HitObject::Invoke(m, p);
}

[shader("miss")]
void Miss(inout P p) { p.v = 7; }
//@ expect-run-error: dx::HitObject::Invoke from closesthit shader `CH` at recursion depth 1 exceeds the pipeline's MaxTraceRecursionDepth of 1
