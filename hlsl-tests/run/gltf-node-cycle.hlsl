//@ test: run
//@ dispatch: 1
// A glTF node tree with a cycle (root 1 → 2 → 1) is a scene error; the walk used to loop until memory ran out.
/*@run
[scene]
file = "scenes/node-cycle.gltf"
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
//@ expect-run-error: node-cycle.gltf: scene 0: root node 1 is also a child of node 2 (a cycle through the node tree)
