//@ test: run
//@ dispatch: 2x1x1
// 64-bit fields in a ray payload travel through TraceRay by pointer like any other: 8 bytes
// each, aligned to 8 as in DXC (spec/hlsl-subset.md), so this payload is 8 + 4 (+ 4 padding)
// + 8 = 24 bytes. The miss shader writes a double and a uint64_t that do not fit in 32 bits.
RaytracingAccelerationStructure scene;
RWStructuredBuffer<uint> Out;

struct Payload { double t; uint tag; uint64_t stamp; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r;
    r.Origin = float3(x, 0, -10);
    r.Direction = float3(0, 0, 1);
    r.TMin = 0;
    r.TMax = 1000;
    Payload pl;
    pl.t = 0;
    pl.tag = 7 + x;
    pl.stamp = 0;
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, pl);
    // t = 1000 + 2^-20 needs double precision: (t − 1000)·2^20 = 1.
    Out[4 * x + 0] = (uint)((pl.t - 1000) * 1048576.0l);
    Out[4 * x + 1] = pl.tag;
    Out[4 * x + 2] = (uint)(pl.stamp >> 32);
    Out[4 * x + 3] = (uint)pl.stamp;
}

[shader("miss")]
void Miss(inout Payload pl) {
    pl.t = (double)RayTCurrent() + 1.0l / 1048576.0l;
    pl.stamp = ((uint64_t)pl.tag << 32) | 0xFFFFFFFFu;
    pl.tag *= 10;
}
//@ buffer: Out = 8
//@ expect-buffer: Out = 1 70 7 4294967295  1 80 8 4294967295
