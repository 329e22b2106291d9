//@ test: run
//@ dispatch: 1
// A glTF buffer view whose byteStride is less than its elements' size is a scene error (the
// gltf crate asserts it in debug builds and reads overlapping elements otherwise).
/*@run
[scene]
file = "scenes/short-stride.gltf"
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
//@ expect-run-error: short-stride.gltf: mesh 0 primitive 0: the POSITION accessor 0 is F32 Vec3; its buffer view's byteStride 4 is less than the element's 12 bytes
