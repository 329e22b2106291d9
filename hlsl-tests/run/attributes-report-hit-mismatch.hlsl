//@ test: run
//@ size: 1x1
// An intersection shader that reports a different attribute struct than its hit group's
// closest-hit shader takes stops the dispatch with an error naming both shaders.
/*@run
[pipeline]
hit_groups = [{ closest_hit = "CH", intersection = "IS" }]
[[scene.blas]]
name = "box"
[[scene.blas.geometry]]
aabbs = [[-1.0, -1.0, -1.0, 1.0, 1.0, 1.0]]
[[scene.instance]]
blas = "box"
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float4 c; };
struct Small { float r; };
struct Sphere { float3 n; };

[shader("raygeneration")]
void RG() {
    RayDesc r = { float3(0, 0, -3), 0.0, float3(0, 0, 1), 100.0 };
    P p = { float4(0, 0, 0, 0) };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = p.c;
}

[shader("intersection")]
void IS() { Small s = { 1 }; ReportHit(2.5, 0, s); }

[shader("closesthit")]
void CH(inout P p, Sphere a) { p.c = float4(a.n, 1); }

[shader("miss")]
void Miss(inout P p) { }
//@ expect-run-error: intersection shader `IS` reports 4-byte attributes, but closesthit shader `CH` takes `Sphere` (12 bytes)
