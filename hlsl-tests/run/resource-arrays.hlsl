//@ test: run
//@ dispatch: 1
//@ buffer: Out = 9
// Fixed-size resource arrays: each element is its own binding (`Layers[1]`), on consecutive
// registers (t4, t5, t6 here: the run file binds the last one by register), indexed with
// constants (also through a `static const`) or at run time (an index past the end selects a
// null descriptor: reads give 0, writes are dropped), for loads, sampling with an array of
// samplers, GetDimensions and writes.
/*@run
[textures."Layers[0]"]
width = 1
height = 1
data = [1.0]
[textures."Layers[1]"]
width = 1
height = 1
data = [10.0]
[textures."t6"]
width = 1
height = 1
data = [100.0]
[buffers."Weights[1]"]
data = [0.5, 0.25]
[samplers."Samplers[1]"]
filter = "point"
*/
Texture2D<float> Layers[3] : register(t4);
StructuredBuffer<float> Weights[2];
RWStructuredBuffer<float> Out;
RWStructuredBuffer<float> Slots[2];
SamplerState Samplers[2];
static const uint Last = 2;

[numthreads(1, 1, 1)]
void CS() {
    Out[0] = Layers[0].Load(int3(0, 0, 0));
    Out[1] = Layers[1][uint2(0, 0)];
    Out[2] = Layers[Last].Load(int3(0, 0, 0));
    Out[3] = Weights[1][1] + Weights[0][0];        // Weights[0] is unbound: reads 0
    uint w, h;
    Layers[2].GetDimensions(w, h);
    Out[4] = w + h;
    float sum = 0;
    for (uint i = 0; i < 4; i++) {
        sum += Layers[i].Load(int3(0, 0, 0));     // i = 3 is past the end: 0
    }
    Out[5] = sum;                                  // 111
    uint k = (uint)Out[0];                         // 1, not a constant
    Out[6] = Layers[k + 1].SampleLevel(Samplers[k], float2(0.5, 0.5), 0);   // 100
    Slots[k][0] = 5;
    Slots[k + 7][0] = 6;                           // dropped
    Out[7] = Slots[1][0] + Slots[0][0];            // 5 (Slots[0] is unbound)
    Layers[k].GetDimensions(w, h);
    Out[8] = w;
}
//@ buffer: Slots[1] = 1
//@ expect-buffer: Out = 1 10 100 0.25 2 111 100 5 1
