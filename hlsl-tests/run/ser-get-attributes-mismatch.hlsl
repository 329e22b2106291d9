//@ test: run
//@ dispatch: 1x1x1
//@ buffer: Out = 1
// GetAttributes must read the type the hit committed: a triangle's 8-byte barycentrics read
// as a 16-byte struct is a run-time error naming both sizes.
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
RWStructuredBuffer<float> Out;
struct P { uint v; };
struct Wide { float4 w; };

[shader("raygeneration")]
void RG() {
    RayDesc r = { float3(0, 0, 0), 0, float3(0, 0, 1), 100 };
    P p = { 0 };
    dx::HitObject h = dx::HitObject::TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    Wide a;
    h.GetAttributes(a);
    Out[0] = a.w.x;
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.v = 1; }

[shader("miss")]
void Miss(inout P p) { p.v = 7; }
//@ expect-run-error: GetAttributes reads a 16-byte struct, but the hit committed 8-byte attributes
