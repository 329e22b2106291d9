//@ test: run
//@ dispatch: 2x2x1
// `printf` in any stage: C's conversions (flags, width, precision), Vulkan's `%vN…` vectors,
// C escapes. The log is ordered by thread (DispatchRaysIndex, row by row) and, within a thread,
// by print order — a miss shader's line sits under the ray-generation thread that traced it —
// whatever the scheduling. 32-bit values convert as C does: `%u` of -1 is 4294967295.
RaytracingAccelerationStructure scene;
RWStructuredBuffer<float> Out;
struct P { float3 c; };

[shader("raygeneration")]
void RG() {
    uint2 i = DispatchRaysIndex().xy;
    if (i.y == 0) {
        printf("pixel (%u, %u)\tv=%.1v2f %5.2e|%-4d|%04x|%+g %%\n", i.x, i.y, float2(i) * 0.5,
               1234.5, -7, 0xBEEFu * i.x, 0.25);
    } else {
        printf("%u %d %c%c %#o %.3d", -1, 4294967295u, 72, 105, 8u, i.x);
    }
    P p = (P)0;
    RayDesc r = { float3(0, 0, 0), 0.0, float3(0, 0, 1), 10.0 };
    TraceRay(scene, 0, 0xFF, 0, 1, 0, r, p);
    Out[i.y * 2 + i.x] = p.c.x;
}

[shader("miss")]
void Miss(inout P p) {
    printf("miss t=%.1f dir=%v3g flags=%u", RayTCurrent(), WorldRayDirection(), RayFlags());
    p.c = 1;
}
//@ expect-buffer: Out = 1 1 1 1
//@ expect-print: [0, 0, 0] RG: pixel (0, 0)	v=0.0, 0.0 1.23e+03|-7  |0000|+0.25 %
//@ expect-print: [0, 0, 0] Miss: miss t=10.0 dir=0, 0, 1 flags=0
//@ expect-print: [1, 0, 0] RG: pixel (1, 0)	v=0.5, 0.0 1.23e+03|-7  |beef|+0.25 %
//@ expect-print: [1, 0, 0] Miss: miss t=10.0 dir=0, 0, 1 flags=0
//@ expect-print: [0, 1, 0] RG: 4294967295 -1 Hi 010 000
//@ expect-print: [0, 1, 0] Miss: miss t=10.0 dir=0, 0, 1 flags=0
//@ expect-print: [1, 1, 0] RG: 4294967295 -1 Hi 010 001
//@ expect-print: [1, 1, 0] Miss: miss t=10.0 dir=0, 0, 1 flags=0
