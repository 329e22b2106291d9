//@ test: run
//@ dispatch: 2x1x1
//@ buffer: Out = 6
// RWTexture1D, RWTexture2DArray and RWTexture3D: writes through indexing and an interlocked
// add on a layered texel (returning the original 0); threads of one dispatch are unordered,
// so each reads back only what it wrote itself. Sizes come from the run file (no data: zeros).
/*@run
[textures.Line]
width = 4
height = 1
[textures.Layers]
width = 2
height = 2
layers = 3
[textures.Volume]
width = 2
height = 1
layers = 2
*/
RWTexture1D<float> Line;
RWTexture2DArray<uint> Layers;
RWTexture3D<float2> Volume;
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    uint i = id.x;
    Line[i + 1] = 10 + i;
    Layers[uint3(i, 1, 2)] = 100 + i;
    uint before;
    InterlockedAdd(Layers[uint3(i, 0, 1)], 5, before);
    Volume[uint3(i, 0, 1)] = float2(i, 7);
    Line[9] = 1;                                   // outside: dropped
    Out[3 * i] = Line.Load(i + 1) + Line[9];       // 10 + i
    Out[3 * i + 1] = Layers.Load(int3(i, 1, 2)) + 1000 * (Layers[uint3(i, 0, 1)] + before);   // 5100 + i
    uint w, h, e;
    Layers.GetDimensions(w, h, e);
    Out[3 * i + 2] = Volume[uint3(i, 0, 1)].y * 100 + w * 10 + e;   // 700 + 20 + 3
}
//@ expect-buffer: Out = 10 5100 723  11 5101 723
