// Ambient occlusion: from each camera hit, AO_RAYS rays in a cosine-weighted hemisphere around
// the surface normal, each up to aoRadius long; the pixel's brightness is the fraction that
// escape. Random numbers come from a PCG hash of the pixel and the ray's number, so the image
// is the same at any thread count. The shadow-style rays need no closest-hit shader.

RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
StructuredBuffer<float3> Positions;
StructuredBuffer<uint3> Triangles;

cbuffer Params {
    float3 wsCamPos;
    float3 wsCamU, wsCamV, wsCamW;
    float aoRadius;
    uint aoRays;
};

struct Payload { float3 color; };
struct AoPayload { float open; };

// PCG (O'Neill), as a hash: one 32-bit state step and its output permutation.
uint pcg(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

float rand01(inout uint seed) {
    seed = pcg(seed);
    return (seed >> 8) * (1.0 / 16777216.0);
}

// A cosine-weighted direction around n (Malley's method on an orthonormal frame).
float3 cosineDirection(float3 n, inout uint seed) {
    float u = rand01(seed), v = rand01(seed);
    float r = sqrt(u), phi = 6.28318530718 * v;
    float3 t = abs(n.x) > 0.5 ? float3(0, 1, 0) : float3(1, 0, 0);
    float3 b1 = normalize(cross(t, n));
    float3 b2 = cross(n, b1);
    return normalize(r * cos(phi) * b1 + r * sin(phi) * b2 + sqrt(max(0, 1 - u)) * n);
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
void Sky(inout Payload p) { p.color = float3(0.62, 0.7, 0.82); }

[shader("miss")]
void AoMiss(inout AoPayload p) { p.open = 1; }

[shader("closesthit")]
void Surface(inout Payload p, BuiltInTriangleIntersectionAttributes attr) {
    uint3 tri = Triangles[PrimitiveIndex()];
    float3 a = Positions[tri.x], b = Positions[tri.y], c = Positions[tri.z];
    float3 n = normalize(cross(b - a, c - a));
    if (dot(n, WorldRayDirection()) > 0)
        n = -n;
    float3 x = WorldRayOrigin() + RayTCurrent() * WorldRayDirection() + n * 1e-3 * aoRadius;
    uint2 px = DispatchRaysIndex().xy;
    uint seed = pcg(px.x + pcg(px.y));
    float open = 0;
    for (uint i = 0; i < aoRays; i++) {
        RayDesc r = { x, 0, cosineDirection(n, seed), aoRadius };
        AoPayload q = { 0 };
        TraceRay(scene, RAY_FLAG_ACCEPT_FIRST_HIT_AND_END_SEARCH | RAY_FLAG_SKIP_CLOSEST_HIT_SHADER,
                 0xFF, 0, 1, 1, r, q);
        open += q.open;
    }
    p.color = open / aoRays;
}
