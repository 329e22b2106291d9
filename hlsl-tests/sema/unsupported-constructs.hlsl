//@ test: check
// Constructs outside the subset get an explicit error naming them, never a generic syntax
// error. (`class` itself is accepted: HLSL classes are structs.)
RWStructuredBuffer<float> Out;
Texture2D<float4> textures[] : register(t0);
SamplerComparisonState shadowSampler;
RasterizerOrderedBuffer<float> ordered;
//^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0211]: `RasterizerOrderedBuffer` is not supported yet
//= spec/hlsl-subset.md lists what is supported
SamplerState S;
Buffer<double> doubles;
//^^^^^^^^^^^^^^ error[E0211]: 64-bit elements in `Buffer` are not supported yet
//= typed buffers hold 32-bit formats here; a StructuredBuffer takes 64-bit elements
cbuffer Wide { double2x2 basis; };
//             ^^^^^^^^^ error[E0211]: `double2x2`: 64-bit matrices in constant buffers are not supported yet
//             = 64-bit scalars and vectors are supported here; use an array of vectors
class Circle { float r; float Area() { return 3.14 * r * r; } };

[numthreads(1, 1, 1)]
void CS() {
    double d = 1.0;
    double2x2 u = 1;
    float16_t h = 1;
//  ^^^^^^^^^ error[E0211]: `float16_t` is not supported yet
//  = explicit 16-bit types (SM 6.2 with -enable-16bit-types) are not supported yet; half, min16float, min16int and min16uint compile as 32-bit types without -enable-16bit-types
    float w = 1.0;
    float dx = ddx(w);
//             ^^^ error[E0211]: `ddx` is not supported yet
//             = derivatives and pixel-shader intrinsics need quads of pixel-shader invocations: ray-tracing shaders have none, and compute-shader derivatives (SM 6.6) are not simulated
    Out[2] = textures[1].SampleLevel(S, float2(0, 0), 0).x;
    Out[3] = textures[0].CalculateLevelOfDetail(S, float2(0, 0));
//                       ^^^^^^^^^^^^^^^^^^^^^^ error[E0243]: `CalculateLevelOfDetail` needs screen-space derivatives, which ray-tracing stages do not have
//                       = use SampleLevel (or SampleGrad) with an explicit level; compute-shader derivatives (SM 6.6) are not simulated
    Circle c;
    c.r = 2;
    Out[1] = c.Area();                  // HLSL classes are structs
}
