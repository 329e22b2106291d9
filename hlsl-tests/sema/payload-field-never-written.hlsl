//@ test: check
// W0008: a payload field something reads but nothing writes (not the caller before its
// TraceRay, not a hit or miss shader): it reads as zero here, undefined on a GPU. Checked
// only where the module traces with the payload (a library of hit shaders alone does not see
// its callers).
RaytracingAccelerationStructure scene;
RWStructuredBuffer<float> Out;
struct Payload {
    float3 color;
    float distance;
//        ^^^^^^^^ warning[W0008]: payload field `Payload.distance` is read but never written
    uint bounces;
    float seed;
};

[shader("raygeneration")]
void RG() {
    RayDesc r = { float3(0, 0, 0), 0, float3(0, 0, 1), 10 };
    Payload p;
    p.seed = 0.5;
    TraceRay(scene, 0, 0xFF, 0, 1, 0, r, p);
    Out[0] = p.color.x + p.distance + p.bounces + p.seed;
}

[shader("closesthit")]
void CH(inout Payload p, BuiltInTriangleIntersectionAttributes a) {
    p.color = float3(a.barycentrics, p.seed);
    p.bounces += 1;
}

[shader("miss")]
void Miss(inout Payload p) { p.color = 0; }
