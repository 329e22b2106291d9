//@ test: ir
// The IR of the sample's three shaders (a copy of samples/pinhole/pinhole.hlsl without comments).
RWTexture2D<float4> outTex;
cbuffer RayGenData { float3 wsCamPos; float3 wsCamU, wsCamV, wsCamW; };
RaytracingAccelerationStructure sceneAccelStruct;
struct SimpleRayPayload { float3 color; };
static const uint HIT_GROUP = 0;
static const uint NUM_HIT_GROUPS = 1;
static const uint MISS_SHADER = 0;

[shader("raygeneration")]
void PinholeCamera() {
    uint2 curPixel = DispatchRaysIndex().xy;
    uint2 totalPixels = DispatchRaysDimensions().xy;
    float2 pixelCenter = (curPixel + float2(0.5, 0.5)) / totalPixels;
    float2 ndc = float2(2, -2) * pixelCenter + float2(-1, 1);
    float3 pixelRayDir = ndc.x * wsCamU + ndc.y * wsCamV + wsCamW;
    RayDesc ray;
    ray.Origin = wsCamPos;
    ray.Direction = normalize(pixelRayDir);
    ray.TMin = 0.0f;
    ray.TMax = 1e+38f;
    SimpleRayPayload payload = { float3(0, 0, 0) };
    TraceRay(sceneAccelStruct, RAY_FLAG_NONE, 0xFF, HIT_GROUP, NUM_HIT_GROUPS, MISS_SHADER, ray, payload);
    outTex[curPixel] = float4(payload.color, 1.0f);
}

[shader("miss")]
void RayMiss(inout SimpleRayPayload data) { data.color = float3(0, 0, 1); }

[shader("closesthit")]
void RayClosestHit(inout SimpleRayPayload data, BuiltInTriangleIntersectionAttributes attribs) {
    data.color = float3(1, 0, 0);
}
