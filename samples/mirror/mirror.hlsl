// Shadows and reflections with recursion: a mirror sphere and two diffuse spheres over a
// checkered ground plane, lit by a directional light. The spheres are procedural geometry
// (an intersection shader solving the ray-sphere quadratic in object space); the ground is two
// triangles. Every shaded point traces a shadow ray towards the light; the mirror traces a
// reflection ray, up to MAX_BOUNCES deep, which MaxTraceRecursionDepth must allow.

RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;

cbuffer Camera {
    float3 wsCamPos;
    float3 wsCamU, wsCamV, wsCamW;
};

cbuffer Light {
    float3 lightDir;      // towards the light
    float ambient;
};

static const uint MAX_BOUNCES = 3;
static const float3 SPHERE_COLORS[2] = { float3(0.8, 0.15, 0.1), float3(0.1, 0.3, 0.8) };

struct Payload {
    float3 color;
    uint depth;           // reflections so far
};

struct ShadowPayload {
    float visible;
};

struct SphereAttributes {
    float3 normal;        // object space
};

float3 skyColor(float3 dir) {
    float up = saturate(dir.y);
    return lerp(float3(0.75, 0.8, 0.9), float3(0.25, 0.45, 0.85), up);
}

// 1 where nothing lies between p and the light.
float visibility(float3 p, float3 n) {
    RayDesc r;
    r.Origin = p + n * 1e-3;
    r.Direction = normalize(lightDir);
    r.TMin = 0;
    r.TMax = 1e30;
    ShadowPayload sp = { 0 };
    TraceRay(scene, RAY_FLAG_ACCEPT_FIRST_HIT_AND_END_SEARCH | RAY_FLAG_SKIP_CLOSEST_HIT_SHADER,
             0xFF, 0, 1, 1, r, sp);
    return sp.visible;
}

float3 diffuse(float3 albedo, float3 p, float3 n) {
    float lambert = saturate(dot(n, normalize(lightDir)));
    if (lambert > 0)
        lambert *= visibility(p, n);
    return albedo * (ambient + (1 - ambient) * lambert);
}

float3 hitPoint() {
    return WorldRayOrigin() + RayTCurrent() * WorldRayDirection();
}

[shader("raygeneration")]
void Camera() {
    uint2 px = DispatchRaysIndex().xy;
    float2 ndc = float2(2, -2) * ((px + 0.5) / DispatchRaysDimensions().xy) + float2(-1, 1);
    RayDesc r;
    r.Origin = wsCamPos;
    r.Direction = normalize(ndc.x * wsCamU + ndc.y * wsCamV + wsCamW);
    r.TMin = 0;
    r.TMax = 1e30;
    Payload p = { float3(0, 0, 0), 0 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[px] = float4(p.color, 1);
}

[shader("miss")]
void Sky(inout Payload p) {
    p.color = skyColor(WorldRayDirection());
}

[shader("miss")]
void ShadowMiss(inout ShadowPayload sp) {
    sp.visible = 1;
}

[shader("intersection")]
void Sphere() {
    // The unit sphere at the object-space origin; the instance transform places and scales it.
    float3 o = ObjectRayOrigin();
    float3 d = ObjectRayDirection();
    float a = dot(d, d);
    float b = dot(o, d);
    float c = dot(o, o) - 1;
    float disc = b * b - a * c;
    if (disc < 0)
        return;
    float s = sqrt(disc);
    SphereAttributes attr;
    float t = (-b - s) / a;
    if (t < RayTMin())
        t = (-b + s) / a;
    attr.normal = o + t * d;
    ReportHit(t, 0, attr);
}

[shader("closesthit")]
void Ground(inout Payload p, BuiltInTriangleIntersectionAttributes attr) {
    float3 x = hitPoint();
    int2 cell = int2(floor(x.xz));
    float3 albedo = ((cell.x + cell.y) & 1) ? float3(0.85, 0.85, 0.8) : float3(0.25, 0.25, 0.25);
    p.color = diffuse(albedo, x, float3(0, 1, 0));
}

float3 worldNormal(SphereAttributes attr) {
    return normalize(mul((float3x3)ObjectToWorld3x4(), attr.normal));
}

[shader("closesthit")]
void Diffuse(inout Payload p, SphereAttributes attr) {
    p.color = diffuse(SPHERE_COLORS[InstanceID() % 2], hitPoint(), worldNormal(attr));
}

[shader("closesthit")]
void Mirror(inout Payload p, SphereAttributes attr) {
    float3 n = worldNormal(attr);
    float3 x = hitPoint();
    if (p.depth >= MAX_BOUNCES) {
        p.color = skyColor(reflect(WorldRayDirection(), n)) * 0.5;
        return;
    }
    RayDesc r;
    r.Origin = x + n * 1e-3;
    r.Direction = reflect(WorldRayDirection(), n);
    r.TMin = 0;
    r.TMax = 1e30;
    Payload q = { float3(0, 0, 0), p.depth + 1 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, q);
    // A slightly tinted mirror.
    p.color = q.color * float3(0.9, 0.9, 0.85);
}
