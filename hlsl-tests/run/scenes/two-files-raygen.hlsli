// The first file of a two-file library: resources, the payload and ray generation.
#define HIT_MARK 1.0
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct Payload { float4 c; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r = { float3(0, 0, 0), 0.0, float3(0, 0, x == 0 ? 1 : -1), 100.0 };
    Payload p = { float4(0, 0, 0, 0) };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = p.c;
}
