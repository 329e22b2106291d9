//@ test: run
//@ dispatch: 1x1x1
//@ buffer: Out = 1
// A hit object redirected with SetShaderTableIndex to a record past the hit group table is a
// run-time error at Invoke ([policy] bounds-checked shader tables, as for TraceRay), and a
// GetAttributes struct of another size than the committed attributes is one too.
/*@run
[pipeline]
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
    dx::HitObject h = dx::HitObject::TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    h.SetShaderTableIndex(5);
    dx::HitObject::Invoke(h, p);
    Out[0] = p.v;
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.v = 1; }

[shader("miss")]
void Miss(inout P p) { p.v = 7; }
//@ expect-run-error: HitObject::Invoke: hit group record 5 is outside the hit group table (1 records)
