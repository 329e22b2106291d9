// Procedural geometry through intersection shaders, and alpha cut-outs through any-hit:
// - metaballs: three blobs whose field sum(r_i^2 / d_i^2) crosses 1 on the surface, found by
//   marching the ray through the bounding box and refining the crossing by bisection;
// - an analytic sphere (the ray-sphere quadratic);
// - a perforated wall: two triangles, not opaque, whose any-hit shader ignores hits inside a
//   grid of round holes. Shadow rays run the same any-hit shader, so its shadow has holes too.

RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;

cbuffer Camera {
    float3 wsCamPos;
    float3 wsCamU, wsCamV, wsCamW;
};

cbuffer Light {
    float3 lightDir;
    float ambient;
};

static const uint BALLS = 3;
static const float4 BALL[BALLS] = {      // object-space centre, radius
    float4(-0.42, -0.25, 0.0, 0.36),
    float4(0.4, -0.2, 0.1, 0.33),
    float4(0.0, 0.35, -0.1, 0.3),
};
static const uint MARCH_STEPS = 64;
static const uint BISECTIONS = 12;

struct Payload { float3 color; };
struct ShadowPayload { float visible; };
struct NormalAttributes { float3 normal; };   // object space

float field(float3 p) {
    float f = 0;
    for (uint i = 0; i < BALLS; i++) {
        float3 d = p - BALL[i].xyz;
        f += BALL[i].w * BALL[i].w / max(dot(d, d), 1e-6);
    }
    return f;
}

float3 fieldGradient(float3 p) {
    float3 g = 0;
    for (uint i = 0; i < BALLS; i++) {
        float3 d = p - BALL[i].xyz;
        float dd = max(dot(d, d), 1e-6);
        g += -2 * BALL[i].w * BALL[i].w * d / (dd * dd);
    }
    return g;
}

// Where the ray enters and leaves the object's box [-1, 1]^3.
bool boxSpan(float3 o, float3 d, out float t0, out float t1) {
    float3 inv = 1 / d;
    float3 a = (-1 - o) * inv;
    float3 b = (1 - o) * inv;
    float3 lo = min(a, b);
    float3 hi = max(a, b);
    t0 = max(max(lo.x, lo.y), max(lo.z, RayTMin()));
    t1 = min(min(hi.x, hi.y), min(hi.z, RayTCurrent()));
    return t0 <= t1;
}

[shader("intersection")]
void Metaballs() {
    float3 o = ObjectRayOrigin();
    float3 d = ObjectRayDirection();
    float t0, t1;
    if (!boxSpan(o, d, t0, t1))
        return;
    float step = (t1 - t0) / MARCH_STEPS;
    float prev = t0;
    for (uint i = 1; i <= MARCH_STEPS; i++) {
        float t = t0 + step * i;
        if (field(o + t * d) >= 1) {
            float lo = prev, hi = t;
            for (uint k = 0; k < BISECTIONS; k++) {
                float mid = 0.5 * (lo + hi);
                if (field(o + mid * d) >= 1) hi = mid; else lo = mid;
            }
            NormalAttributes attr;
            attr.normal = -fieldGradient(o + hi * d);
            ReportHit(hi, 0, attr);
            return;
        }
        prev = t;
    }
}

[shader("intersection")]
void Sphere() {
    float3 o = ObjectRayOrigin();
    float3 d = ObjectRayDirection();
    float a = dot(d, d), b = dot(o, d), c = dot(o, o) - 1;
    float disc = b * b - a * c;
    if (disc < 0)
        return;
    float t = (-b - sqrt(disc)) / a;
    if (t < RayTMin())
        t = (-b + sqrt(disc)) / a;
    NormalAttributes attr;
    attr.normal = o + t * d;
    ReportHit(t, 0, attr);
}

// The wall's texture coordinates: its two triangles (0, 1, 2) and (0, 2, 3) cover the unit square.
float2 wallUV(BuiltInTriangleIntersectionAttributes attr) {
    float3 w = float3(1 - attr.barycentrics.x - attr.barycentrics.y, attr.barycentrics);
    float2 c0 = float2(0, 0);
    float2 c1 = PrimitiveIndex() == 0 ? float2(0, 1) : float2(1, 1);
    float2 c2 = PrimitiveIndex() == 0 ? float2(1, 1) : float2(1, 0);
    return w.x * c0 + w.y * c1 + w.z * c2;
}

[shader("anyhit")]
void CutOut(inout Payload p, BuiltInTriangleIntersectionAttributes attr) {
    float2 cell = frac(wallUV(attr) * 5) - 0.5;
    if (dot(cell, cell) < 0.35 * 0.35)
        IgnoreHit();
}

[shader("anyhit")]
void ShadowCutOut(inout ShadowPayload p, BuiltInTriangleIntersectionAttributes attr) {
    float2 cell = frac(wallUV(attr) * 5) - 0.5;
    if (dot(cell, cell) < 0.35 * 0.35)
        IgnoreHit();
}

float visibility(float3 p, float3 n) {
    RayDesc r = { p + n * 1e-3, 0, normalize(lightDir), 1e30 };
    ShadowPayload sp = { 0 };
    // Shadow rays use the second hit group of each pair (stride 2) and miss shader 1.
    TraceRay(scene, RAY_FLAG_ACCEPT_FIRST_HIT_AND_END_SEARCH | RAY_FLAG_SKIP_CLOSEST_HIT_SHADER,
             0xFF, 1, 2, 1, r, sp);
    return sp.visible;
}

float3 shade(float3 albedo, float3 n) {
    float3 x = WorldRayOrigin() + RayTCurrent() * WorldRayDirection();
    if (dot(n, WorldRayDirection()) > 0)
        n = -n;
    float lambert = saturate(dot(n, normalize(lightDir)));
    if (lambert > 0)
        lambert *= visibility(x, n);
    return albedo * (ambient + (1 - ambient) * lambert);
}

float3 worldNormal(float3 n) {
    return normalize(mul((float3x3)ObjectToWorld3x4(), n));
}

[shader("raygeneration")]
void Camera() {
    uint2 px = DispatchRaysIndex().xy;
    float2 ndc = float2(2, -2) * ((px + 0.5) / DispatchRaysDimensions().xy) + float2(-1, 1);
    RayDesc r = { wsCamPos, 0, normalize(ndc.x * wsCamU + ndc.y * wsCamV + wsCamW), 1e30 };
    Payload p = { float3(0, 0, 0) };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 2, 0, r, p);
    outTex[px] = float4(p.color, 1);
}

[shader("miss")]
void Sky(inout Payload p) {
    p.color = lerp(float3(0.8, 0.75, 0.7), float3(0.35, 0.45, 0.7), saturate(WorldRayDirection().y));
}

[shader("miss")]
void ShadowMiss(inout ShadowPayload sp) { sp.visible = 1; }

[shader("closesthit")]
void Floor(inout Payload p, BuiltInTriangleIntersectionAttributes attr) {
    p.color = shade(float3(0.7, 0.7, 0.65), float3(0, 1, 0));
}

[shader("closesthit")]
void Wall(inout Payload p, BuiltInTriangleIntersectionAttributes attr) {
    float2 uv = wallUV(attr);
    p.color = shade(lerp(float3(0.9, 0.6, 0.2), float3(0.9, 0.85, 0.3), uv.y), float3(0, 0, -1));
}

[shader("closesthit")]
void Blob(inout Payload p, NormalAttributes attr) {
    p.color = shade(float3(0.3, 0.75, 0.45), worldNormal(attr.normal));
}

[shader("closesthit")]
void Ball(inout Payload p, NormalAttributes attr) {
    p.color = shade(float3(0.55, 0.35, 0.8), worldNormal(attr.normal));
}
