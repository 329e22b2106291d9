//@ test: run
//@ dispatch: 1
// A GLB file whose header length is shorter than the header itself is a scene error (the
// gltf crate subtracted 12 from it and overflowed).
/*@run
[scene]
file = "scenes/short-header.glb"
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
//@ expect-run-error: short-header.glb: the GLB header gives a length of 5 bytes, less than the header's 12
