//@ test: run
//@ dispatch: 1
// A glTF primitive whose POSITION names an accessor the file does not have is a scene error
// naming it (the gltf crate's own validation indexed past its accessors and panicked).
/*@run
[scene]
file = "scenes/position-no-accessor.gltf"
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
//@ expect-run-error: position-no-accessor.gltf: mesh 0 primitive 0: the POSITION attribute names accessor 0, but the file has 0
