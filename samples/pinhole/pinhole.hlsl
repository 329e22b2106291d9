// The pinhole camera from the closing slides of "Introduction to DirectX Raytracing: Shaders"
// (SIGGRAPH 2018), with the slide typos repaired: `RWTexture` is `RWTexture2D`, `wsCamZ` is
// `wsCamW`, `BuiltinIntersectionAttribs` is `BuiltInTriangleIntersectionAttributes`, and the
// shader-table constants the slides leave to the application are declared here.
// Red where the rays hit geometry, blue where they miss.

RWTexture2D<float4> outTex;               // Output texture

cbuffer RayGenData {                      // World-space camera data
    float3 wsCamPos;
    float3 wsCamU, wsCamV, wsCamW;
};

RaytracingAccelerationStructure sceneAccelStruct;

struct SimpleRayPayload {
    float3 color;
};

static const uint HIT_GROUP = 0;          // RayContributionToHitGroupIndex
static const uint NUM_HIT_GROUPS = 1;     // MultiplierForGeometryContributionToHitGroupIndex
static const uint MISS_SHADER = 0;        // MissShaderIndex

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

    TraceRay(sceneAccelStruct, RAY_FLAG_NONE, 0xFF,
             HIT_GROUP, NUM_HIT_GROUPS, MISS_SHADER,
             ray, payload);

    outTex[curPixel] = float4(payload.color, 1.0f);
}

[shader("miss")]
void RayMiss(inout SimpleRayPayload data) {
    data.color = float3(0, 0, 1);
}

[shader("closesthit")]
void RayClosestHit(inout SimpleRayPayload data,
                   BuiltInTriangleIntersectionAttributes attribs) {
    data.color = float3(1, 0, 0);
}
