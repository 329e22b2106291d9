//@ test: run
//@ dispatch: 1
//@ buffer: Out = 6
// Constructs from real DXR shaders (a path tracer's closest-hit): members named like their
// type (`Vertex Vertex;`, read as `hit.Vertex.Position` and, inside a method, as
// `Vertex.Normal`), local arrays sized by their initializer (`float3 normals[] = { … }`), a
// method whose `for (;;)` loop only leaves by `return`, and a constructor converting
// float → uint without a warning (it is an explicit conversion).
RWStructuredBuffer<float> Out;

struct Vertex { float3 Position, Normal; };
struct Random {
    uint Seed;
    float Next() { Seed = Seed * 1664525 + 1013904223; return (Seed >> 8) / 16777216.0; }
    float Below(float limit) {
        for (;;) {
            float v = Next();
            if (v < limit) return v;
        }
    }
};
struct HitRecord {
    Vertex Vertex;
    Random Random;
    void Flip() { Vertex.Normal = -Vertex.Normal; }
};

[numthreads(1, 1, 1)]
void CS() {
    HitRecord hit;
    hit.Vertex.Position = float3(1, 2, 3);
    hit.Vertex.Normal = float3(0, 1, 0);
    hit.Flip();
    Out[0] = hit.Vertex.Position.z + hit.Vertex.Normal.y;          // 3 − 1
    const float3 normals[] = { float3(1, 0, 0), hit.Vertex.Normal, float3(0, 0, 4) };
    Out[1] = normals[2].z + normals[1].y;                          // 4 − 1
    float weights[] = { 1, 2, 3, 4, 5 };
    float sum = 0;
    for (uint i = 0; i < 5; i++) sum += weights[i];
    Out[2] = sum;                                                  // 15
    hit.Random.Seed = 7;
    float r = hit.Random.Below(0.25);
    Out[3] = r < 0.25 ? 1 : 0;                                     // 1
    Out[4] = hit.Random.Seed != 7 ? 1 : 0;                         // the state advanced: 1
    uint2 texel = uint2(float2(2.75, 1.5) * float2(2, 2));         // truncates: 5, 3
    Out[5] = texel.x * 10 + texel.y;                               // 53
}
//@ expect-buffer: Out = 2 3 15 1 1 53
