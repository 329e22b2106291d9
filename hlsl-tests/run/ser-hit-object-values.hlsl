//@ test: run
//@ dispatch: 1x1x1
//@ buffer: Out = 10
// Hit objects are values: a copy is independent (SetShaderTableIndex on it leaves the
// original alone), and one declared in an array or a struct is a NOP with identity matrices,
// like a lone declaration.
/*@run
[pipeline]
hit_groups = [{ closest_hit = "CH" }, { closest_hit = "CH" }]
miss = ["Miss"]
[[scene.blas]]
name = "tri"
[[scene.blas.geometry]]
positions = [[-4.0, -4.0, 5.0], [4.0, -4.0, 5.0], [-4.0, 4.0, 5.0]]
indices = [[0, 1, 2]]
[[scene.instance]]
blas = "tri"
translate = [0.0, 0.0, 1.0]
*/
RaytracingAccelerationStructure scene;
RWStructuredBuffer<float> Out;
struct P { uint v; };
struct Holder { uint n; dx::HitObject h; };

[shader("raygeneration")]
void RG() {
    RayDesc r = { float3(-3, -3, 0), 0, float3(0, 0, 1), 100 };
    P p = { 0 };
    dx::HitObject arr[2];
    arr[0] = dx::HitObject::TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    dx::HitObject copy = arr[0];
    copy.SetShaderTableIndex(1);
    Holder k;
    Out[0] = arr[0].GetShaderTableIndex();
    Out[1] = copy.GetShaderTableIndex();
    Out[2] = arr[0].GetObjectToWorld3x4()[2][3];
    Out[3] = arr[1].IsNop();
    Out[4] = arr[1].GetObjectToWorld3x4()[0][0];
    Out[5] = arr[1].GetWorldToObject4x3()[1][1];
    Out[6] = k.h.IsNop();
    Out[7] = k.h.GetObjectToWorld3x4()[2][2];
    Out[8] = k.h.GetWorldToObject3x4()[0][1];
    Out[9] = arr[0].GetWorldToObject3x4()[2][3];
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.v = 1; }
[shader("miss")]
void Miss(inout P p) { p.v = 2; }
//@ expect-buffer: Out = 0 1 1 1 1 1 1 1 0 -1
