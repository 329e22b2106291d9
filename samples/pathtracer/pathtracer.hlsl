// A small path tracer: diffuse, emissive and glass surfaces with materials from the OBJ file's
// MTL (Kd: base colour; Ke: emission; d < 1: glass of index 1.5), several samples per pixel,
// next bounces chosen by the material's callable shader (the material switch), light sampled
// directly at diffuse vertices (next-event estimation towards the ceiling lamp, whose quad the
// run file gives again), and Russian roulette after a few bounces. The path loop runs in ray
// generation, so TraceRay never nests (MaxTraceRecursionDepth 1); random numbers are a PCG hash
// of pixel and sample, so the image is the same at any thread count.
//
// With USE_SER (ser.toml), each bounce is traced with shader execution reordering (DXR 1.2):
// dx::HitObject::TraceRay, then dx::MaybeReorderThread by the hit's material, then
// dx::HitObject::Invoke, so the threads that go on into the same material run together. The
// image is the same bytes as without.

RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;

struct Material {
    float4 baseColor;
    float4 emissive;
    float metallic;
    float roughness;
    float alphaCutoff;
    uint doubleSided;
};

StructuredBuffer<float3> Positions;
StructuredBuffer<uint3> Triangles;
StructuredBuffer<uint> TriangleMaterials;
StructuredBuffer<Material> Materials;

cbuffer Params {
    float3 wsCamPos;
    float3 wsCamU, wsCamV, wsCamW;
    uint spp;
    uint maxBounces;
    float3 lightCorner;   // the lamp: corner + a·edge1 + b·edge2, a, b in [0, 1]
    float3 lightEdge1;
    float3 lightEdge2;
    float3 lightEmission;
};

static const uint DIFFUSE = 0, GLASS = 1, EMISSIVE = 2;   // callable shader indices
static const float IOR = 1.5;
static const float EPS = 1e-4;
#ifdef USE_SER
static const uint MATERIAL_BITS = 4;  // the scene has fewer than 16 materials
#endif

struct HitPayload {
    float t;              // < 0: the ray escaped
    float3 normal;        // geometric, as wound in the file
    uint material;
};

// What a material's callable shader gets and gives back.
struct Scatter {
    float3 position;      // in: the hit point
    float3 incoming;      // in: the ray direction
    float3 normal;        // in: the geometric normal
    float3 baseColor;     // in
    float3 emissive;      // in
    uint seed;            // in/out: the random state
    float3 origin;        // out: the next ray's origin (offset off the surface)
    float3 direction;     // out: the next ray's direction
    float3 weight;        // out: throughput factor (BSDF · cos / pdf)
    float3 emitted;       // out: light added at this vertex
    uint absorbed;        // out: 1 ends the path
    uint diffuse;         // out: 1 where the lamp is sampled directly (weight = albedo)
    float3 facing;        // out: the normal on the side the ray came from
};

struct ShadowPayload { float visible; };

uint pcg(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

float rand01(inout uint seed) {
    seed = pcg(seed);
    return (seed >> 8) * (1.0 / 16777216.0);
}

// The lamp's light reaching `origin` (normal n) directly, for a diffuse surface of `albedo`:
// one uniformly sampled point on the quad, estimator albedo/π · Le · cosθ · cosθ_L · A / d².
float3 directLight(float3 origin, float3 n, float3 albedo, inout uint seed) {
    float3 p = lightCorner + rand01(seed) * lightEdge1 + rand01(seed) * lightEdge2;
    float3 toLight = p - origin;
    float d2 = dot(toLight, toLight);
    float d = sqrt(d2);
    float3 l = toLight / d;
    float3 area = cross(lightEdge1, lightEdge2);
    float cosS = dot(n, l);
    float cosL = abs(dot(normalize(area), l));
    if (cosS <= 0 || cosL <= 0)
        return 0;
    RayDesc r = { origin, 0, l, d * (1 - 1e-3) };
    ShadowPayload sp = { 0 };
    TraceRay(scene, RAY_FLAG_ACCEPT_FIRST_HIT_AND_END_SEARCH | RAY_FLAG_SKIP_CLOSEST_HIT_SHADER,
             0xFF, 0, 1, 1, r, sp);
    return sp.visible * albedo / 3.14159265 * lightEmission * cosS * cosL * length(area) / d2;
}

[shader("raygeneration")]
void Camera() {
    uint2 px = DispatchRaysIndex().xy;
    float2 dims = DispatchRaysDimensions().xy;
    float3 sum = 0;
    for (uint s = 0; s < spp; s++) {
        uint seed = pcg(px.x + pcg(px.y + pcg(s)));
        float2 jitter = float2(rand01(seed), rand01(seed));
        float2 ndc = float2(2, -2) * ((px + jitter) / dims) + float2(-1, 1);
        RayDesc ray = { wsCamPos, 0, normalize(ndc.x * wsCamU + ndc.y * wsCamV + wsCamW), 1e30 };
        float3 throughput = 1;
        float3 radiance = 0;
        // Light found by a bounce off a diffuse surface was already counted by directLight.
        bool countEmission = true;
        for (uint bounce = 0; bounce < maxBounces; bounce++) {
            HitPayload h = { -1, float3(0, 0, 0), 0 };
#ifdef USE_SER
            dx::HitObject hit = dx::HitObject::TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, ray, h);
            // The material picks the callable shader below: group the threads by it (misses
            // sort after hits by themselves).
            uint material = hit.IsHit() ? TriangleMaterials[hit.GetPrimitiveIndex()] : 0;
            dx::MaybeReorderThread(hit, material, MATERIAL_BITS);
            dx::HitObject::Invoke(hit, h);
#else
            TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, ray, h);
#endif
            if (h.t < 0)
                break;
            Material m = Materials[h.material];
            Scatter sc;
            sc.position = ray.Origin + h.t * ray.Direction;
            sc.incoming = ray.Direction;
            sc.normal = h.normal;
            sc.baseColor = m.baseColor.rgb;
            sc.emissive = m.emissive.rgb;
            sc.seed = seed;
            sc.origin = 0; sc.direction = 0; sc.weight = 0; sc.emitted = 0; sc.absorbed = 0;
            sc.diffuse = 0; sc.facing = 0;
            uint kind = any(m.emissive.rgb > 0) ? EMISSIVE : (m.baseColor.a < 1 ? GLASS : DIFFUSE);
            CallShader(kind, sc);
            if (countEmission)
                radiance += throughput * sc.emitted;
            if (sc.absorbed != 0)
                break;
            seed = sc.seed;
            countEmission = sc.diffuse == 0;
            if (sc.diffuse != 0)
                radiance += throughput * directLight(sc.origin, sc.facing, sc.baseColor, seed);
            throughput *= sc.weight;
            if (bounce >= 3) {
                float p = min(max(throughput.r, max(throughput.g, throughput.b)), 0.95);
                if (rand01(seed) >= p)
                    break;
                throughput /= p;
            }
            ray.Origin = sc.origin;
            ray.Direction = sc.direction;
        }
        sum += radiance;
    }
    outTex[px] = float4(sum / spp, 1);
}

[shader("miss")]
void Escape(inout HitPayload h) {
    h.t = -1;
}

[shader("miss")]
void ShadowMiss(inout ShadowPayload sp) {
    sp.visible = 1;
}

[shader("closesthit")]
void Hit(inout HitPayload h, BuiltInTriangleIntersectionAttributes attr) {
    uint3 tri = Triangles[PrimitiveIndex()];
    float3 a = Positions[tri.x], b = Positions[tri.y], c = Positions[tri.z];
    h.t = RayTCurrent();
    h.normal = normalize(cross(b - a, c - a));
    h.material = TriangleMaterials[PrimitiveIndex()];
}

[shader("callable")]
void Diffuse(inout Scatter sc) {
    float3 n = dot(sc.normal, sc.incoming) < 0 ? sc.normal : -sc.normal;
    // Cosine-weighted: BSDF (albedo / pi) · cos / pdf (cos / pi) = albedo.
    float u = rand01(sc.seed), v = rand01(sc.seed);
    float r = sqrt(u), phi = 6.28318530718 * v;
    float3 t = abs(n.x) > 0.5 ? float3(0, 1, 0) : float3(1, 0, 0);
    float3 b1 = normalize(cross(t, n));
    float3 b2 = cross(n, b1);
    sc.direction = normalize(r * cos(phi) * b1 + r * sin(phi) * b2 + sqrt(max(0, 1 - u)) * n);
    sc.origin = sc.position + n * EPS;
    sc.weight = sc.baseColor;
    sc.diffuse = 1;
    sc.facing = n;
}

[shader("callable")]
void Glass(inout Scatter sc) {
    bool entering = dot(sc.normal, sc.incoming) < 0;
    float3 n = entering ? sc.normal : -sc.normal;
    float eta = entering ? 1 / IOR : IOR;
    float cosi = -dot(sc.incoming, n);
    float3 refracted = refract(sc.incoming, n, eta);
    // Schlick's approximation of the Fresnel reflectance.
    float r0 = (1 - IOR) / (1 + IOR);
    r0 *= r0;
    float fresnel = r0 + (1 - r0) * pow(1 - cosi, 5);
    bool tir = dot(refracted, refracted) == 0;
    if (tir || rand01(sc.seed) < fresnel) {
        sc.direction = reflect(sc.incoming, n);
        sc.origin = sc.position + n * EPS;
    } else {
        sc.direction = normalize(refracted);
        sc.origin = sc.position - n * EPS;
    }
    sc.weight = sc.baseColor;
}

[shader("callable")]
void Emissive(inout Scatter sc) {
    sc.emitted = sc.emissive;
    sc.absorbed = 1;
}
