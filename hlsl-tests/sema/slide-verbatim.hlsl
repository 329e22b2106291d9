//@ test: check
// The shader code of the talk's last slides, as printed (from the "Combine With Simple Ray
// Type" slide on). The slides leave the shader-table constants to the application; they are the
// only lines added. It has exactly three mistakes, each reported with a suggestion.
static const uint HIT_GROUP = 0;
static const uint NUM_HIT_GROUPS = 1;
static const uint MISS_SHADER = 0;

RWTexture<float4> outTex; // Output texture
//^^^^^^^^^ error[E0201]: unknown type `RWTexture`
//= help: did you mean `RWTexture2D`?
cbuffer RayGenData { // World-space camera data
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
float2 pixelCenter = (curPixel + float2(0.5,0.5)) / totalPixels;
float2 ndc = float2(2,-2) * pixelCenter + float2(-1,1);
float3 pixelRayDir = ndc.x * wsCamU + ndc.y * wsCamV + wsCamZ;
//                                                     ^^^^^^ error[E0200]: cannot find `wsCamZ` in this scope
//                                                     = help: did you mean `wsCamW`?
RayDesc ray;
ray.Origin = wsCamPos;
ray.Direction = normalize( pixelRayDir );
ray.TMin = 0.0f;
ray.TMax = 1e+38f;
SimpleRayPayload payload = { float3(0, 0, 0) };
TraceRay( sceneAccelStruct, RAY_FLAG_NONE, 0xFF,
        HIT_GROUP, NUM_HIT_GROUPS, MISS_SHADER,
        ray, payload );
outTex[curPixel] = float4( payload.color, 1.0f );
}
[shader("miss")]
void RayMiss(inout SimpleRayPayload data)
{
    data.color = float3(0, 0, 1);
}
[shader("closesthit")]
void RayClosestHit(inout SimpleRayPayload data,
        BuiltinIntersectionAttribs attribs)
//      ^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0201]: unknown type `BuiltinIntersectionAttribs`
//      = help: did you mean `BuiltInTriangleIntersectionAttributes`?
{
    data.color = float3(1, 0, 0);
}
