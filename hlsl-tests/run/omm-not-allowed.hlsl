//@ test: run
//@ dispatch: 1x1x1
//@ buffer: Out = 1
// A ray that meets an opacity micromap in a pipeline without ALLOW_OPACITY_MICROMAPS is
// stopped with an error naming the flag ([policy]: DXR leaves it undefined).
/*@run
[[scene.blas]]
name = "tri"
[[scene.blas.geometry]]
positions = [[-4.0, -4.0, 5.0], [4.0, -4.0, 5.0], [-4.0, 4.0, 5.0]]
indices = [[0, 1, 2]]
omm = { maps = [{ format = 2, level = 0, states = [1] }] }
[[scene.instance]]
blas = "tri"
*/
RaytracingAccelerationStructure scene;
RWStructuredBuffer<uint> Out;
struct P { uint v; };

[shader("raygeneration")]
void RG() {
    RayDesc r = { float3(-3, -3, 0), 0, float3(0, 0, 1), 100 };
    P p = { 0 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    Out[0] = p.v;
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.v = 1; }
[shader("miss")]
void Miss(inout P p) { p.v = 2; }
//@ expect-run-error: but the pipeline does not allow them: set its flag ALLOW_OPACITY_MICROMAPS
