//@ test: run
//@ dispatch: 8x1x1
//@ wave-size: 4
//@ buffer: Out = 8
// [policy] Outside ray generation and compute, each invocation is a wave of its own: in the
// miss shader (every ray misses: no scene), lane 0 is the only active lane, whatever the lane
// of the ray-generation thread that traced the ray. WaveGetLaneCount is the wave size.
RaytracingAccelerationStructure scene;
RWStructuredBuffer<uint4> Out;
struct Payload { uint4 w; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r;
    r.Origin = float3(x, 0, -1);
    r.Direction = float3(0, 0, 1);
    r.TMin = 0;
    r.TMax = 10;
    Payload p = (Payload)0;
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    Out[x] = p.w + uint4(0, 0, 0, 100 * WaveGetLaneIndex());
}

[shader("miss")]
void Miss(inout Payload p) {
    p.w = uint4(WaveGetLaneIndex(), WaveActiveCountBits(true), WaveIsFirstLane(),
                WaveGetLaneCount() + WaveActiveSum(uint(WorldRayOrigin().x)) * 10);
}
//@ expect-buffer: Out = 0 1 1 4  0 1 1 114  0 1 1 224  0 1 1 334
//@ expect-buffer: Out = 0 1 1 44  0 1 1 154  0 1 1 264  0 1 1 374
