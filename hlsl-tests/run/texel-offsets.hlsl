//@ test: run
//@ dispatch: 1
//@ buffer: Out = 6
// Texel offsets: Texture2D.Load(int3, int2 offset) adds the offset to the texel coordinate, and
// SampleLevel/SampleGrad(…, int2 offset) move the sample point by whole texels. A 4×2 texture
// holds 10·y + x; point sampling at the centre of texel (1, 0).
/*@run
[textures.Tex]
width = 4
height = 2
data = [0.0, 1.0, 2.0, 3.0, 10.0, 11.0, 12.0, 13.0]
[samplers.Nearest]
filter = "point"
address = "clamp"
*/
Texture2D<float> Tex;
SamplerState Nearest;
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS() {
    float2 uv = float2(0.375, 0.25);
    Out[0] = Tex.Load(int3(1, 0, 0), int2(1, 1));                  // (2, 1)
    Out[1] = Tex.Load(int3(1, 0, 0), int2(-1, 0));                 // (0, 0)
    Out[2] = Tex.SampleLevel(Nearest, uv, 0, int2(2, 0));          // (3, 0)
    Out[3] = Tex.SampleLevel(Nearest, uv, 0, int2(-1, 1));         // (0, 1)
    Out[4] = Tex.SampleGrad(Nearest, uv, float2(0, 0), float2(0, 0), int2(1, 1));  // (2, 1)
    Out[5] = Tex.SampleLevel(Nearest, uv, 0);                      // (1, 0)
}
//@ expect-buffer: Out = 12 0 3 10 12 1
