//@ test: run
//@ dispatch: 1
//@ buffer: Out = 5
// Fixed-size resource arrays: each element is its own binding (`Layers[1]`), on consecutive
// registers (t4, t5, t6 here: the run file binds the last one by register), indexed with
// constants (also through a `static const`). Dynamic indexing is an error (sema case
// resource-arrays.hlsl).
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
*/
Texture2D<float> Layers[3] : register(t4);
StructuredBuffer<float> Weights[2];
RWStructuredBuffer<float> Out;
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
}
//@ expect-buffer: Out = 1 10 100 0.25 2
