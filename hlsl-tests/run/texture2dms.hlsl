//@ test: run
//@ dispatch: 1
//@ buffer: Out = 6
// `Texture2DMS<T>` (a resolve pass's input, or only declared in a shared descriptor-table
// header): `Load(int2 xy, int sample)` and `GetDimensions(w, h, samples)`. A texture bound
// from the run file has one sample; another sample index reads 0, as an index out of range.
/*@run
[textures.Msaa]
width = 2
height = 1
data = [0.5, 0.0, 0.0, 1.0, 0.25, 0.0, 0.0, 1.0]
*/
Texture2DMS<float4> Msaa;
Texture2DMS<float4> Unused[] : register(t0, space4);
RWStructuredBuffer<float> Out;

[shader("raygeneration")]
void RG() {
    Out[0] = Msaa.Load(int2(0, 0), 0).x;
    Out[1] = Msaa.Load(int2(1, 0), 0).x;
    Out[2] = Msaa.Load(int2(1, 0), 1).x;
    uint w, h, samples;
    Msaa.GetDimensions(w, h, samples);
    Out[3] = w;
    Out[4] = h;
    Out[5] = samples;
}
//@ expect-buffer: Out = 0.5 0.25 0 2 1 1
