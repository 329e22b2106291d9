//@ test: run
//@ dispatch: 4
//@ buffer: Out = 4
// File-scope `static const` tables (sample offsets, weights, light lists, matrices), as real
// shaders declare them: arrays (sized, or by their initializer list), structs and matrices
// with initializer lists, indexed at run time. They live in static memory like `static`
// variables and are read-only (writing one is E0206: sema/static-const-aggregates.hlsl).
RWStructuredBuffer<float> Out;
static const float2 kOffsets[4] = { float2(0, 1), float2(1, 0), float2(-1, 0), float2(0, -1) };
static const float kWeights[] = { 0.5, 0.25, 0.125, 0.0625 };
struct Light { float3 position; float power; };
static const Light kLights[2] = { { float3(0, 1, 0), 2 }, { float3(1, 0, 0), 3 } };
static const float3x3 kSwapXY = { 0, 1, 0, 1, 0, 0, 0, 0, 1 };

[numthreads(4, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    uint i = id.x;
    float2 o = mul(float3(kOffsets[i], 0), kSwapXY).xy;   // (x, y) → (y, x)
    Out[i] = o.x * 10 + o.y + kWeights[i] * 16 + kLights[i & 1].power * 100;
}
// i = 0: (1, 0) → 10 + 0 + 8 + 200;  1: (0, 1) → 0 + 1 + 4 + 300;
// 2: (0, −1) → −1 + 2 + 200;          3: (−1, 0) → −10 + 1 + 300
//@ expect-buffer: Out = 218 305 201 291
