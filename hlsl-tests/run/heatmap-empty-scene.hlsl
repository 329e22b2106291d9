//@ test: run
//@ dispatch: 2x1x1
// Heatmaps (`--heatmap`) over an empty scene: a TraceRay reaches recursion depth 1 and visits
// no BVH node and tests no triangle; a thread that traces nothing stays at depth 0.
RaytracingAccelerationStructure scene;
RWStructuredBuffer<float> Out;

struct Payload { float hit; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    Payload p = { -1 };
    if (x == 0) {
        RayDesc r = { float3(0, 0, -10), 0, float3(0, 0, 1), 1000 };
        TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    }
    Out[x] = p.hit;
}

[shader("miss")]
void Miss(inout Payload p) { p.hit = 0; }
//@ expect-buffer: Out = 0 -1
//@ expect-heat: nodes 0 0 = 0
//@ expect-heat: triangles 0 0 = 0
//@ expect-heat: anyhit 0 0 = 0
//@ expect-heat: depth 0 0 = 1
//@ expect-heat: depth 1 0 = 0
//@ expect-heat: nodes 1 0 = 0
