// Inline ray tracing (DXR 1.1): the scene of samples/mirror rendered by a compute shader, with
// no ray-tracing pipeline at all. Camera rays and shadow rays are RayQuery objects; the spheres
// are procedural primitives, so the shader intersects each candidate box itself and commits
// the sphere's hit, as an intersection shader would. The mirror is shown as polished grey.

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

static const float3 SPHERE_COLORS[3] = {
    float3(0.7, 0.7, 0.72), float3(0.8, 0.15, 0.1), float3(0.1, 0.3, 0.8)
};

// The nearer crossing of the unit sphere within [tmin, tmax], in object space.
bool unitSphere(float3 o, float3 d, float tmin, float tmax, out float t) {
    float a = dot(d, d), b = dot(o, d), c = dot(o, o) - 1;
    float disc = b * b - a * c;
    t = 0;
    if (disc < 0)
        return false;
    t = (-b - sqrt(disc)) / a;
    if (t < tmin)
        t = (-b + sqrt(disc)) / a;
    return t >= tmin && t <= tmax;
}

float visibility(float3 p, float3 n) {
    RayDesc r = { p + n * 1e-3, 0, normalize(lightDir), 1e30 };
    RayQuery<RAY_FLAG_ACCEPT_FIRST_HIT_AND_END_SEARCH> q;
    q.TraceRayInline(scene, RAY_FLAG_NONE, 0xFF, r);
    while (q.Proceed()) {
        if (q.CandidateType() == CANDIDATE_PROCEDURAL_PRIMITIVE) {
            float t;
            if (unitSphere(q.CandidateObjectRayOrigin(), q.CandidateObjectRayDirection(),
                           q.RayTMin(), q.CommittedRayT(), t))
                q.CommitProceduralPrimitiveHit(t);
        }
    }
    return q.CommittedStatus() == COMMITTED_NOTHING ? 1 : 0;
}

[numthreads(8, 8, 1)]
void Render(uint3 id : SV_DispatchThreadID) {
    uint2 dims;
    outTex.GetDimensions(dims.x, dims.y);
    float2 ndc = float2(2, -2) * ((id.xy + 0.5) / dims) + float2(-1, 1);
    RayDesc r = { wsCamPos, 0, normalize(ndc.x * wsCamU + ndc.y * wsCamV + wsCamW), 1e30 };

    RayQuery<RAY_FLAG_NONE> q;
    q.TraceRayInline(scene, RAY_FLAG_NONE, 0xFF, r);
    float3 normal = 0;
    while (q.Proceed()) {
        if (q.CandidateType() == CANDIDATE_PROCEDURAL_PRIMITIVE) {
            float t;
            if (unitSphere(q.CandidateObjectRayOrigin(), q.CandidateObjectRayDirection(),
                           q.RayTMin(), q.CommittedRayT(), t)) {
                q.CommitProceduralPrimitiveHit(t);
                float3 n = q.CandidateObjectRayOrigin() + t * q.CandidateObjectRayDirection();
                normal = normalize(mul((float3x3)q.CandidateObjectToWorld3x4(), n));
            }
        }
    }

    float3 color;
    if (q.CommittedStatus() == COMMITTED_NOTHING) {
        color = lerp(float3(0.75, 0.8, 0.9), float3(0.25, 0.45, 0.85), saturate(r.Direction.y));
    } else {
        float3 x = r.Origin + q.CommittedRayT() * r.Direction;
        float3 albedo;
        if (q.CommittedStatus() == COMMITTED_TRIANGLE_HIT) {
            // The ground: a checkerboard in the xz plane.
            int2 cell = int2(floor(x.xz));
            albedo = ((cell.x + cell.y) & 1) ? float3(0.85, 0.85, 0.8) : float3(0.25, 0.25, 0.25);
            normal = float3(0, 1, 0);
        } else {
            albedo = SPHERE_COLORS[q.CommittedInstanceIndex() - 1];
        }
        float lambert = saturate(dot(normal, normalize(lightDir)));
        if (lambert > 0)
            lambert *= visibility(x, normal);
        color = albedo * (ambient + (1 - ambient) * lambert);
    }
    outTex[id.xy] = float4(color, 1);
}
