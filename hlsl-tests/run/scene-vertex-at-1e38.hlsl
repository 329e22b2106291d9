//@ test: run
//@ dispatch: 1
// One vertex at 1e38 in a single-mesh scene (`[scene] positions`): a run-file error naming the
// triangle and the coordinate (the BVH builder used to panic on it).
/*@run
[scene]
positions = [[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [0.0, 1.0, 1e38]]
indices = [[0, 1, 2]]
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
//@ expect-run-error: scene: triangle 0 has the coordinate 1e38, beyond ±4.611686e18 (2^62)
