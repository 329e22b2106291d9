// Instancing: one bottom-level structure (the embedded octahedron) placed 25 times with its
// own transform, InstanceID and InstanceMask. The colour comes from InstanceID(); the normal is
// the triangle's, taken to world space with the instance's ObjectToWorld3x4(). Shadow rays
// trace with mask 0x01 only: the instances in mask 0x02 (every other one on the diagonal) cast
// no shadow, though camera rays (mask 0xFF) see them.

RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
StructuredBuffer<float3> Positions;
StructuredBuffer<uint3> Triangles;
StructuredBuffer<uint4> Geometries;        // first triangle, first vertex, material, count
StructuredBuffer<uint> InstanceGeometry;   // per instance: its first record in Geometries

cbuffer Camera {
    float3 wsCamPos;
    float3 wsCamU, wsCamV, wsCamW;
};

cbuffer Light {
    float3 lightDir;
    float ambient;
};

struct Payload { float3 color; };
struct ShadowPayload { float visible; };

float3 hue(float h) {
    float3 k = frac(h + float3(0, 2.0 / 3, 1.0 / 3));
    return saturate(abs(k * 6 - 3) - 1) * 0.7 + 0.2;
}

float visibility(float3 p, float3 n) {
    RayDesc r = { p + n * 1e-3, 0, normalize(lightDir), 1e30 };
    ShadowPayload sp = { 0 };
    TraceRay(scene, RAY_FLAG_ACCEPT_FIRST_HIT_AND_END_SEARCH | RAY_FLAG_SKIP_CLOSEST_HIT_SHADER,
             0x01, 0, 1, 1, r, sp);
    return sp.visible;
}

float3 shade(float3 albedo, float3 n) {
    float3 x = WorldRayOrigin() + RayTCurrent() * WorldRayDirection();
    float lambert = saturate(dot(n, normalize(lightDir)));
    if (lambert > 0)
        lambert *= visibility(x, n);
    return albedo * (ambient + (1 - ambient) * lambert);
}

[shader("raygeneration")]
void Camera() {
    uint2 px = DispatchRaysIndex().xy;
    float2 ndc = float2(2, -2) * ((px + 0.5) / DispatchRaysDimensions().xy) + float2(-1, 1);
    RayDesc r = { wsCamPos, 0, normalize(ndc.x * wsCamU + ndc.y * wsCamV + wsCamW), 1e30 };
    Payload p = { float3(0, 0, 0) };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[px] = float4(p.color, 1);
}

[shader("miss")]
void Sky(inout Payload p) {
    p.color = lerp(float3(0.9, 0.85, 0.8), float3(0.4, 0.5, 0.75), saturate(WorldRayDirection().y * 2));
}

[shader("miss")]
void ShadowMiss(inout ShadowPayload sp) { sp.visible = 1; }

[shader("closesthit")]
void Gem(inout Payload p, BuiltInTriangleIntersectionAttributes attr) {
    uint4 g = Geometries[InstanceGeometry[InstanceIndex()] + GeometryIndex()];
    uint3 tri = Triangles[g.x + PrimitiveIndex()];
    float3 a = Positions[tri.x], b = Positions[tri.y], c = Positions[tri.z];
    float3 n = normalize(mul((float3x3)ObjectToWorld3x4(), cross(b - a, c - a)));
    if (dot(n, WorldRayDirection()) > 0)
        n = -n;
    p.color = shade(hue(InstanceID() / 25.0), n);
}

[shader("closesthit")]
void Ground(inout Payload p, BuiltInTriangleIntersectionAttributes attr) {
    p.color = shade(float3(0.75, 0.75, 0.72), float3(0, 1, 0));
}
