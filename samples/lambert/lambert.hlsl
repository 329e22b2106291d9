// Lambert shading of a real mesh: the closest-hit shader reads the hit triangle's vertices from
// buffers (filled by the run file from the scene mesh), computes the face normal, and shades it
// with one directional light and an ambient term. Faces seen from behind are lit as front faces.
// `spp` rays per pixel (run file `[cbuffer] spp`, or `--set cbuffer.spp=16`) at the points of
// the R2 low-discrepancy sequence, averaged: spp = 1 is the pixel centre.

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

cbuffer Sampling {
    uint spp;            // rays per pixel (0 counts as 1)
};

struct Payload { float3 color; };

[shader("raygeneration")]
void RayGen() {
    uint2 px = DispatchRaysIndex().xy;
    uint n = max(spp, 1);
    float3 sum = 0;
    for (uint s = 0; s < n; s++) {
        float2 jitter = frac(0.5 + s * float2(0.75487766, 0.56984029));
        float2 ndc = float2(2, -2) * ((px + jitter) / (float2)DispatchRaysDimensions().xy)
                   + float2(-1, 1);
        RayDesc ray;
        ray.Origin = wsCamPos;
        ray.Direction = normalize(ndc.x * wsCamU + ndc.y * wsCamV + wsCamW);
        ray.TMin = 0;
        ray.TMax = 1e30;
        Payload p = { float3(0, 0, 0) };
        TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, ray, p);
        sum += p.color;
    }
    outTex[px] = float4(sum / n, 1);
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
