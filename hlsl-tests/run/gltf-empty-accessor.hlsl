//@ test: run
//@ dispatch: 1
// A glTF accessor with no elements is a scene error (the gltf crate computed count - 1 and
// overflowed; found by the scene fuzzer).
/*@run
[scene]
file = "scenes/empty-accessor.gltf"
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
//@ expect-run-error: empty-accessor.gltf: mesh 0 primitive 0: the POSITION accessor 0 is F32 Vec3; it has no elements
