//@ test: run
//@ dispatch: 3x2x1
// `--dispatch` with a ray-generation shader and no [scene]: the acceleration structure is
// empty, so every TraceRay runs the miss shader; there is no output texture, and the RW buffer
// gets one element per ray-generation thread (6).
RaytracingAccelerationStructure scene;
RWStructuredBuffer<float2> Out;

struct Payload { float t; float hit; };

[shader("raygeneration")]
void RG() {
    uint2 p = DispatchRaysIndex().xy;
    RayDesc r;
    r.Origin = float3(p.x, p.y, -10);
    r.Direction = float3(0, 0, 1);
    r.TMin = 0;
    r.TMax = 1000;
    Payload pl = { -1, 0 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, pl);
    Out[p.y * DispatchRaysDimensions().x + p.x] = float2(pl.t, pl.hit + p.x + 10 * p.y);
}

[shader("miss")]
void Miss(inout Payload pl) {
    pl.t = RayTCurrent();
}

[shader("closesthit")]
void Hit(inout Payload pl, in BuiltInTriangleIntersectionAttributes a) {
    pl.hit = 100;
}
//@ expect-buffer: Out = 1000 0  1000 1  1000 2  1000 10  1000 11  1000 12
