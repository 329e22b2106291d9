//@ test: run
//@ dispatch: 1
//@ buffer: Out = 3
// A user function named like an intrinsic overloads it (engines define a five-parameter
// `refract` that also reports total internal reflection): calls with its parameter count run
// it, the others the intrinsic.
RWStructuredBuffer<float3> Out;

bool refract(float3 i, float3 n, float eta, out float3 t, float scale) {
    t = (i + n) * eta * scale;
    return eta < 1;
}

float3 saturate(float3 v, float lo) { return max(v, lo); }

[shader("raygeneration")]
void RG() {
    float3 t;
    bool ok = refract(float3(1, 0, 0), float3(0, 1, 0), 0.5, t, 4);
    Out[0] = float3(t.xy, ok);
    Out[1] = refract(float3(0, -1, 0), float3(0, 1, 0), 1.0);
    Out[2] = saturate(float3(-1, 0.5, 2), 0.25) + saturate(float3(-1, 0.5, 2));
}
//@ expect-buffer: Out = 2 2 1  0 -1 0  0.25 1 3
