//@ test: run
//@ dispatch: 4
//@ buffer: Out = 4
// A `static const` table with an initializer list gets a hidden init function; template
// instances declared after it must still find their own signatures (this used to index past
// the end of the signature list and panic).
RWStructuredBuffer<float> Out;
static const float2 kPairs[2] = { float2(1, 2), float2(3, 4) };
template<typename T> T Twice(T v) { return v + v; }

[shader("raygeneration")]
void RG() {
    uint i = DispatchRaysIndex().x;
    float2 p = Twice(kPairs[i & 1]);
    Out[i] = p.x + Twice(p.y);
}
//@ expect-buffer: Out = 10 22 10 22
