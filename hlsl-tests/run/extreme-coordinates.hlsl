//@ test: run
//@ dispatch: 1
// A geometry whose coordinates the BVH builder cannot bound (beyond ±2^62: the squared extent
// overflows f32) is a run-file error naming the geometry and the triangle, not a crash; the
// unit triangle beside it is fine.
/*@run
[[scene.blas]]
name = "huge"
[[scene.blas.geometry]]
positions = [[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [0.0, 1.0, 1.0], [-1e19, -1e19, 0.0], [1e19, -1e19, 0.0], [0.0, 1e19, 1e19]]
indices = [[0, 1, 2], [3, 4, 5]]
[[scene.instance]]
blas = "huge"
*/
RaytracingAccelerationStructure scene;
RWStructuredBuffer<float> Out;
struct Payload { float t; };

[shader("raygeneration")]
void RG() {
    RayDesc r = { float3(0.25, 0.25, 0), 0.0, float3(0, 0, 1), 100.0 };
    Payload p = { -1 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    Out[0] = p.t;
}

[shader("miss")]
void Miss(inout Payload p) { p.t = -2; }
//@ expect-run-error: [[scene.blas]] "huge" geometry 0: triangle 1 has the coordinate -1e19, beyond ±4.611686e18 (2^62)
