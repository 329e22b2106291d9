//@ test: run
//@ dispatch: 1
//@ buffer: Out = 5
// Functions with resource parameters (as in the D3D12 samples' `Load3x16BitIndices(offset,
// Indices)`): one instance per resource passed (the IR names them `Sum[A]`), which reads that
// binding directly; writable resources too, and through another such function.
/*@run
[buffers.A]
data = [1.0, 2.0]
[buffers.B]
data = [10.0, 20.0]
[buffers.Indices]
data = [7, 8, 9, 10]
*/
ByteAddressBuffer Indices;
StructuredBuffer<float> A;
StructuredBuffer<float> B;
RWStructuredBuffer<float> Out;

uint3 Load3(uint offset, ByteAddressBuffer buf) { return buf.Load3(offset); }
float Sum(StructuredBuffer<float> s, uint n) {
    float t = 0;
    for (uint i = 0; i < n; i++) {
        t += s[i];
    }
    return t;
}
float Twice(StructuredBuffer<float> s) { return Sum(s, 2) * 2; }
void Write(RWStructuredBuffer<float> o, uint i, float v) { o[i] = v; }

[numthreads(1, 1, 1)]
void CS() {
    Out[0] = Sum(A, 2);                     // 3
    Out[1] = Sum(B, 2);                     // 30
    Out[2] = Twice(A);                      // 6
    Write(Out, 3, Load3(4, Indices).y);     // bytes 4..16: (8, 9, 10) → 9
    Write(Out, 4, Sum(B, 1));               // 10
}
//@ expect-buffer: Out = 3 30 6 9 10
