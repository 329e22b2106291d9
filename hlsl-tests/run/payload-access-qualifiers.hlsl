//@ test: run
//@ dispatch: 1
//@ buffer: Out = 2
// Payload access qualifiers (SM 6.6+, on by default from 6.7): `struct [raypayload]` and
// `field : read(…) : write(…)` are checked, then the payload is copied whole in and out of each
// shader ([policy] fact sheet §3: fields the qualifiers leave undefined may hold any value, so
// keeping them is allowed). sema/payload-access-qualifiers.hlsl has the errors.
RaytracingAccelerationStructure scene;
RWStructuredBuffer<float> Out;
struct [raypayload] Payload {
    float4 color : read(caller) : write(closesthit, miss);
    uint depth : read(closesthit, miss) : write(caller);
};
[shader("raygeneration")]
void RG() {
    RayDesc r; r.Origin = 0; r.Direction = float3(0, 0, 1); r.TMin = 0; r.TMax = 10;
    Payload p; p.depth = 1; p.color = 0;
    TraceRay(scene, 0, 0xFF, 0, 1, 0, r, p);
    Out[0] = p.color.x;          // 1 · 3
    Out[1] = p.depth;            // 1: left as the caller wrote it
}
[shader("miss")] void M(inout Payload p) { p.color = float4(p.depth * 3, 0, 0, 0); }
//@ expect-buffer: Out = 3 1
