//@ test: run
//@ dispatch: 1
//@ buffer: Out = 5
// Texture2D.Gather*: one channel of the 2×2 texels bilinear filtering would blend, in D3D's
// order (u0, v1), (u1, v1), (u1, v0), (u0, v0), with the sampler's address modes and an
// optional texel offset. The 3×2 texture holds (10·x + y, 100 + x, 0, 0.5) at texel (x, y).
// At uv (0.5, 0.5) the footprint is texels x 1–2, y 0–1; at (0, 0) it is x −1–0, y −1–0,
// which wrap to 2 and 1 (wrap) or clamp to 0 (clamp). A one-component texture gathers 0 for
// green and 1 for alpha.
/*@run
[textures.Tex]
width = 3
height = 2
data = [0, 100, 0, 0.5,   10, 101, 0, 0.5,   20, 102, 0, 0.5,
        1, 100, 0, 0.5,   11, 101, 0, 0.5,   21, 102, 0, 0.5]
[textures.Mono]
width = 1
height = 1
data = [7]
[samplers.Wrap]
filter = "linear"
address = "wrap"
[samplers.Clamp]
filter = "point"
address = "clamp"
*/
Texture2D<float4> Tex;
Texture2D<float> Mono;
SamplerState Wrap;
SamplerState Clamp;
RWStructuredBuffer<float4> Out;

[numthreads(1, 1, 1)]
void CS() {
    Out[0] = Tex.GatherRed(Wrap, float2(0.5, 0.5));
    Out[1] = Tex.Gather(Wrap, float2(0.0, 0.0));
    Out[2] = Tex.GatherRed(Clamp, float2(0.0, 0.0));
    Out[3] = float4(Tex.GatherGreen(Clamp, float2(0.5, 0.5), int2(1, 0)).xy,
                    Tex.GatherAlpha(Clamp, float2(0.5, 0.5)).zw);
    Out[4] = float4(Mono.GatherGreen(Clamp, float2(0.5, 0.5)).x, Mono.GatherAlpha(Clamp, float2(0.5, 0.5)).y,
                    Mono.GatherRed(Clamp, float2(0.5, 0.5)).zw);
}
//@ expect-buffer: Out = 11 21 20 10   20 0 1 21   0 0 0 0   102 102 0.5 0.5   0 1 7 7
