//@ test: run
//@ dispatch: 1
// A glTF index accessor of FLOAT type is a scene error naming the accessor (the gltf crate's reader panics on it).
/*@run
[scene]
file = "scenes/float-indices.gltf"
*/
RaytracingAccelerationStructure scene;
RWStructuredBuffer<float> Out;
struct P { float t; };

[shader("raygeneration")]
void RG() {
    RayDesc r = { float3(0.2, 0.2, 0), 0.0, float3(0, 0, 1), 100.0 };
    P p = { -1 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    Out[0] = p.t;
}

[shader("miss")]
void Miss(inout P p) { p.t = 0; }
//@ expect-run-error: float-indices.gltf: mesh 0 primitive 0: the index accessor 1 is F32 Scalar; indices must be unsigned byte, short or int scalars
