// Lambert shading of a real mesh: the closest-hit shader reads the hit triangle's vertices from
// buffers (filled by the run file from the scene mesh), computes the face normal, and shades it
// with one directional light and an ambient term. Faces seen from behind are lit as front faces.

RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
StructuredBuffer<float3> Positions;
StructuredBuffer<uint3> Triangles;

cbuffer Camera {
    float3 wsCamPos;
    float3 wsCamU, wsCamV, wsCamW;
};

cbuffer Light {
    float3 lightDir;     // towards the light
    float3 albedo;
    float ambient;
};

struct Payload { float3 color; };

[shader("raygeneration")]
void RayGen() {
    uint2 px = DispatchRaysIndex().xy;
    float2 ndc = float2(2, -2) * ((px + 0.5) / (float2)DispatchRaysDimensions().xy) + float2(-1, 1);
    RayDesc ray;
    ray.Origin = wsCamPos;
    ray.Direction = normalize(ndc.x * wsCamU + ndc.y * wsCamV + wsCamW);
    ray.TMin = 0;
    ray.TMax = 1e30;
    Payload p = { float3(0, 0, 0) };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, ray, p);
    outTex[px] = float4(p.color, 1);
}

[shader("closesthit")]
void Shade(inout Payload p, BuiltInTriangleIntersectionAttributes attr) {
    uint3 tri = Triangles[PrimitiveIndex()];
    float3 v0 = Positions[tri.x], v1 = Positions[tri.y], v2 = Positions[tri.z];
    float3 n = normalize(cross(v1 - v0, v2 - v0));
    if (dot(n, WorldRayDirection()) > 0) n = -n;
    float lambert = saturate(dot(n, normalize(lightDir)));
    p.color = albedo * (ambient + (1 - ambient) * lambert);
}

[shader("miss")]
void Sky(inout Payload p) {
    p.color = float3(0.05, 0.06, 0.09);
}
