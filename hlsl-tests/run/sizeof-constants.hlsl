//@ test: run
//@ dispatch: 1
//@ buffer: Out = 3
// `sizeof(T)` is a constant expression: array sizes, template arguments and constants built
// from it (engines size their packed records so).
struct Record { float4 a; float b; };  // 20 bytes
template<uint N> uint Words() { return N / 4; }
static const uint kWords = sizeof(Record) / 4;
RWStructuredBuffer<float> Out;

[shader("raygeneration")]
void RG() {
    float scratch[sizeof(Record) / 4];
    for (uint i = 0; i < kWords; i++) scratch[i] = i;
    Out[0] = scratch[kWords - 1];
    Out[1] = Words<sizeof(Record)>();
    Out[2] = sizeof(scratch);
}
//@ expect-buffer: Out = 4 5 20
