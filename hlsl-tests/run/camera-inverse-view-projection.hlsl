//@ test: run
//@ size: 4x3
// The [camera] block fills an inverse view-projection matrix (`projectionToWorld`, row-vector
// convention as in the D3D12 raytracing samples: mul(float4(ndc, 0, 1), M), then divide by w)
// and a float4 position (w = 1) besides the U, V, W basis. Both ways give the same primary ray
// for every pixel: the shader writes the distance between the two directions (0), and for one
// pixel the camera position. Normals of a mesh without them are computed (area-weighted):
// the quad faces −z.
/*@run
[camera]
position = [1.0, 2.0, -5.0]
look_at = [0.0, 0.0, 10.0]
up = [0.0, 1.0, 0.0]
vfov = 60.0
fields = { position = "cameraPosition", u = "wsCamU", v = "wsCamV", w = "wsCamW", inverse_view_projection = "projectionToWorld" }
[scene]
positions = [[-1.0, -1.0, 10.0], [-1.0, 1.0, 10.0], [1.0, 1.0, 10.0], [1.0, -1.0, 10.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[buffers.Normals]
scene = "normals"
[buffers.Out]
count = 14
*/
cbuffer SceneConstants {
    float4x4 projectionToWorld;
    float4 cameraPosition;
    float3 wsCamU;
    float3 wsCamV;
    float3 wsCamW;
};
RaytracingAccelerationStructure scene;
RWTexture2D<float4> outTex;
StructuredBuffer<float3> Normals;
RWStructuredBuffer<float> Out;

[shader("raygeneration")]
void RG() {
    uint2 index = DispatchRaysIndex().xy;
    float2 xy = index + 0.5;
    float2 screenPos = xy / DispatchRaysDimensions().xy * 2.0 - 1.0;
    screenPos.y = -screenPos.y;
    float4 world = mul(float4(screenPos, 0, 1), projectionToWorld);
    world.xyz /= world.w;
    float3 d1 = normalize(world.xyz - cameraPosition.xyz);
    float3 d2 = normalize(screenPos.x * wsCamU + screenPos.y * wsCamV + wsCamW);
    Out[index.y * 4 + index.x] = length(d1 - d2);
    if (index.x == 0 && index.y == 0) {
        Out[12] = cameraPosition.x + 10 * cameraPosition.y + 100 * cameraPosition.w;
        Out[13] = Normals[0].z + 10 * Normals[2].x;
    }
    outTex[index] = float4(d1, 1);
}
//@ expect-buffer: Out = 0 0 0 0  0 0 0 0  0 0 0 0  121 -1 ~2e-5
