//@ test: run
//@ dispatch: 1
//@ buffer: Out = 8
// Functions returning structs (copied into the caller's result), also from methods,
// through early returns and as arguments of other calls; RayDesc built by a helper, as real
// ray-generation shaders do.
RWStructuredBuffer<float> Out;
RaytracingAccelerationStructure scene;

struct Hit { float t; uint id; float3 n; };
struct Basis {
    float3 u;
    float3 v;
    Basis Swapped() { Basis b; b.u = v; b.v = u; return b; }
};

Hit MakeHit(float t, uint id) {
    Hit h;
    h.t = t;
    h.id = id;
    h.n = float3(0, 0, -1);
    if (t < 0) {
        h.id = 99;
        return h;               // early return of an aggregate
    }
    h.t *= 2;
    return h;
}

struct Row { float v[3]; };
Row Ramp(float s) {
    Row r = { s, 2 * s, 3 * s };
    return r;
}

RayDesc MakeRay(float3 o) {
    RayDesc r;
    r.Origin = o;
    r.Direction = float3(0, 0, 1);
    r.TMin = 0.5;
    r.TMax = 100;
    return r;
}

float Sum(Hit h) { return h.t + h.id; }

[numthreads(1, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    Hit a = MakeHit(1.5 + id.x, 7);
    Out[0] = a.t + a.id;                    // 3 + 7
    Out[1] = MakeHit(-1, 7).id;             // 99
    Out[2] = Sum(MakeHit(2, 1));            // 4 + 1
    Row r = Ramp(2);
    Out[3] = r.v[0] + r.v[1] + r.v[2];      // 12
    Basis b = { float3(1, 0, 0), float3(0, 1, 0) };
    Out[4] = b.Swapped().u.y;               // 1
    RayDesc ray = MakeRay(float3(1, 2, 3));
    Out[5] = ray.Origin.y + ray.TMin;       // 2.5
    Out[6] = MakeHit(0.25, 0).n.z;          // -1
    Out[7] = MakeRay(float3(0, 0, 0)).TMax; // 100
}
//@ expect-buffer: Out = 10 99 5 12 1 2.5 -1 100
