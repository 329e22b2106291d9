//@ test: run
//@ size: 4x1
// Buffers and textures from a run file embedded in the shader: StructuredBuffer of structs,
// typed Buffer, ByteAddressBuffer loads and stores, GetDimensions, InterlockedAdd, a
// Texture2D read with Load and sampled with point and linear filtering, and bounds-checked
// accesses (out-of-range reads give 0, writes are dropped).
/*@run
[buffers.Items]
data = [1.5, 2, 10,   -0.5, 7, 20,   3.25, 1, 30]
[buffers.Scales]
data = [2.0, 3.0]
[buffers.Raw]
data = [5, 6, 7, 8]
[buffers.Out]
count = 16
[buffers.Counter]
count = 1
[textures.Tex]
width = 2
height = 1
data = [0.0, 1.0]
[samplers.Nearest]
filter = "point"
address = "clamp"
[samplers.Smooth]
filter = "linear"
address = "clamp"
*/
struct Item { float weight; int count; uint id; };

StructuredBuffer<Item> Items;
Buffer<float> Scales;
RWByteAddressBuffer Raw;
RWStructuredBuffer<float4> Out;
RWStructuredBuffer<uint> Counter;
Texture2D<float> Tex;
SamplerState Nearest;
SamplerState Smooth;
RWTexture2D<float4> outTex;

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    InterlockedAdd(Counter[0], x + 1);
    if (x == 0) {
        uint n, stride;
        Items.GetDimensions(n, stride);
        Item it = Items[2];
        Out[0] = float4(n, stride, it.weight * Scales[1], it.id);
        Out[1] = float4(Items[1].count, Items.Load(0).weight, Items[5].weight, Scales[9]);
    } else if (x == 1) {
        uint bytes;
        Raw.GetDimensions(bytes);
        uint2 v = Raw.Load2(4);
        Raw.Store(12, v.x + v.y);
        Raw.Store(64, 99);
        Out[2] = float4(bytes, v, Raw.Load(400));
    } else if (x == 2) {
        uint w, h;
        Tex.GetDimensions(w, h);
        Out[3] = float4(w, h, Tex.Load(int3(1, 0, 0)), Tex.SampleLevel(Nearest, float2(0.2, 0.5), 0));
    } else {
        // Linear filtering between texel centres 0.25 (value 0) and 0.75 (value 1).
        Out[4] = float4(Tex.SampleLevel(Smooth, float2(0.5, 0.5), 0), Tex.SampleLevel(Smooth, float2(0.375, 0.5), 0),
                        Tex.SampleLevel(Smooth, float2(0.0, 0.5), 0), 0);
        Out[100] = float4(1, 1, 1, 1);
    }
    outTex[DispatchRaysIndex().xy] = float4(x, 0, 0, 1);
}
//@ expect-pixel: 3 0 = 3 0 0 1
//@ expect-buffer: Counter = 10
//@ expect-buffer: Raw = 5 6 7 13
//@ expect-buffer: Out = 3 12 9.75 30  7 1.5 0 0  16 6 7 0  2 1 1 0  0.5 0.25 0 0  0 0 0 0  0 0 0 0  0 0 0 0  0 0 0 0  0 0 0 0  0 0 0 0  0 0 0 0  0 0 0 0  0 0 0 0  0 0 0 0  0 0 0 0
