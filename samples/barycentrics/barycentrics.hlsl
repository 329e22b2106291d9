// The seed talk's whole example ("Introduction to DirectX Raytracing: Shaders", SIGGRAPH 2018):
// a pinhole camera in ray generation, a closest-hit shader that colours each hit by its
// barycentric coordinates (1 - x - y, x, y), and a miss shader that paints a sky gradient.

RWTexture2D<float4> outTex;

cbuffer RayGenData {
    float3 wsCamPos;
    float3 wsCamU, wsCamV, wsCamW;
};

RaytracingAccelerationStructure sceneAccelStruct;

struct SimpleRayPayload {
    float3 color;
};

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
    TraceRay(sceneAccelStruct, RAY_FLAG_NONE, 0xFF, 0, 1, 0, ray, payload);
    outTex[curPixel] = float4(payload.color, 1.0f);
}

[shader("miss")]
void RayMiss(inout SimpleRayPayload data) {
    // From a dark blue at the horizon to a light one overhead.
    float up = saturate(WorldRayDirection().y * 0.5 + 0.5);
    data.color = lerp(float3(0.05, 0.07, 0.15), float3(0.35, 0.5, 0.8), up);
}

[shader("closesthit")]
void RayClosestHit(inout SimpleRayPayload data,
                   BuiltInTriangleIntersectionAttributes attribs) {
    float2 b = attribs.barycentrics;
    data.color = float3(1 - b.x - b.y, b.x, b.y);
}
