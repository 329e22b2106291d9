//@ test: run
//@ dispatch: 1
// A triangle whose index is past its geometry's vertices is a run-file error naming the
// geometry, the triangle and the index — checked before the scene data (vertex normals for
// `scene = "…"` buffers) reads any vertex, which used to panic.
/*@run
[[scene.blas]]
name = "bad"
[[scene.blas.geometry]]
positions = [[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [0.0, 1.0, 1.0]]
indices = [[0, 1, 5]]
[[scene.instance]]
blas = "bad"
[buffers.Normals]
scene = "normals"
*/
RaytracingAccelerationStructure scene;
StructuredBuffer<float3> Normals;
RWStructuredBuffer<float> Out;
struct Payload { float t; };

[shader("raygeneration")]
void RG() {
    RayDesc r = { float3(0.25, 0.25, 0), 0.0, float3(0, 0, 1), 100.0 };
    Payload p = { -1 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    Out[0] = p.t + Normals[0].z;
}

[shader("miss")]
void Miss(inout Payload p) { p.t = -2; }
//@ expect-run-error: [[scene.blas]] "bad" geometry 0: triangle 0 uses vertex index 5, but the mesh has 3 vertices
