//@ test: run
//@ dispatch: 1
// A glTF node that lists itself as its child is a scene error (it used to loop until memory ran out).
/*@run
[scene]
file = "scenes/node-own-child.gltf"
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
//@ expect-run-error: node-own-child.gltf: node 0 is its own child
