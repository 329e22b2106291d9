//@ test: run
//@ size: 2x1
// A ray with a NaN direction is invalid input ([policy] fact sheet §6): it runs the miss shader
// and is counted for a warning; it never reaches the BVH.
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float3 c; };

[shader("raygeneration")]
void RG() {
    uint2 px = DispatchRaysIndex().xy;
    float zero = px.y;
    float d = px.x == 0 ? 1.0 : (zero / zero);
    RayDesc r = { float3(0.25, 0.25, -3), 0.0, float3(0, 0, d), 100.0 };
    P p = { float3(0, 0, 0) };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[px] = float4(p.c, 1);
}

[shader("miss")]
void Miss(inout P p) { p.c = float3(0, 0, 1); }

[shader("closesthit")]
void Hit(inout P p, BuiltInTriangleIntersectionAttributes a) {
    // t along the unnormalized direction, and the barycentrics of the hit.
    p.c = float3(RayTCurrent(), a.barycentrics);
}
//@ expect-pixel: 1 0 = 0 0 1 1
// The face x + y - z = 1 of the octahedron, triangle (0,1,0) (1,0,0) (0,0,-1): t = 2.5,
// barycentrics (0.25, 0.5).
//@ expect-pixel: 0 0 = 2.5 0.25 0.5 1 ~1e-5
