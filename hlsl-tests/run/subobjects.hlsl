//@ test: run
//@ size: 2x1
// DXR subobjects declared in the library (as in the D3D12 LibrarySubobjects sample): without a
// [pipeline] hit_groups list, the hit groups are the library's TriangleHitGroup subobjects in
// order (here any-hit AH with closest-hit CH; without them the default would be one group per
// closest-hit shader and no any-hit), and RaytracingShaderConfig/RaytracingPipelineConfig give
// the payload limit and recursion depth. Root signatures are accepted (adjacent strings join)
// and have no effect on the CPU. Pixel 0 hits a non-opaque quad (AH marks, CH shades), pixel 1
// misses.
/*@run
[scene]
positions = [[-1.0, -1.0, 2.0], [-1.0, 1.0, 2.0], [1.0, 1.0, 2.0], [1.0, -1.0, 2.0]]
indices = [[0, 1, 2], [0, 2, 3]]
*/
GlobalRootSignature MyGlobalRootSignature =
{
    "DescriptorTable( UAV( u0 ) ),"
    "SRV( t0 )"
};
TriangleHitGroup MyHitGroup = { "AH", "CH" };
RaytracingShaderConfig MyShaderConfig = { 16, 8 };
RaytracingPipelineConfig MyPipelineConfig = { 1 };

RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float4 c; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r = { float3(0, 0, 0), 0.0, float3(0, 0, x == 0 ? 1 : -1), 100.0 };
    P p = { float4(0, 0, 0, 0) };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = p.c;
}

[shader("anyhit")]
void AH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.c.y = 1; }

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.c.x = RayTCurrent(); p.c.w = 1; }

[shader("closesthit")]
void OtherCH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.c = 9; }

[shader("miss")]
void Miss(inout P p) { p.c = float4(0, 0, 1, 1); }
//@ expect-pixel: 0 0 = 2 1 0 1
//@ expect-pixel: 1 0 = 0 0 1 1
