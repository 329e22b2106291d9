//@ test: run
//@ dispatch: 1
// A binary PLY file that ends inside its second face is a scene error naming the byte where
// it ends (the PLY reader counted lines, which a binary payload does not have).
/*@run
[scene]
file = "scenes/truncated-binary.ply"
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
//@ expect-run-error: truncated-binary.ply: byte 239: Unexpected end of file while reading binary element 'face' (expected 2, got 1)
