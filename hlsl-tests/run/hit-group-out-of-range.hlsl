//@ test: run
//@ size: 2x2
// RayContributionToHitGroupIndex 3 with a one-record hit group table is a runtime error that
// names the thread and the index ([policy] bounds-checked shader tables).
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float3 c; };

[shader("raygeneration")]
void RG() {
    RayDesc r = { float3(0, 0, -3), 0.0, float3(0, 0, 1), 100.0 };
    P p = { float3(0, 0, 0) };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 3, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = float4(p.c, 1);
}

[shader("closesthit")]
void Hit(inout P p, BuiltInTriangleIntersectionAttributes a) { p.c = float3(1, 0, 0); }
//@ expect-run-error: hit group index 3 is outside the hit group table (1 records)
