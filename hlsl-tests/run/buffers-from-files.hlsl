//@ test: run
//@ dispatch: 1
// Buffers from files (run file `[buffers.NAME] file = …`): raw little-endian words (.bin) and
// JSON arrays of numbers, nested arrays flattened, converted to the element's scalar kinds.
/*@run
[buffers.Raw]
file = "data/four-words.bin"
[buffers.Points]
file = "data/points.json"
[buffers.Out]
count = 6
*/
ByteAddressBuffer Raw;
StructuredBuffer<float3> Points;
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS() {
    uint n, stride;
    Points.GetDimensions(n, stride);
    Out[0] = Raw.Load(0);
    Out[1] = (int)Raw.Load(4);          // 0xFFFFFFFF
    Out[2] = asfloat(Raw.Load(12));     // 1.0f
    Out[3] = Points[0].y;
    Out[4] = Points[1].y;
    Out[5] = n * 10 + stride;
}
//@ expect-buffer: Out = 7 -1 1 -2 5.25 32
