//@ test: ir
// A constant table in the IR: `constant offset O` in the library's constant block, filled by
// `const_init`; a table whose initializer reads a constant buffer stays a `static`, filled by
// `static_init` at the start of every invocation.
RWStructuredBuffer<float> Out;
float scale;
static const float kWeights[3] = { 0.25, 0.5, sqrt(0.0625) };
static const float kScaled[2] = { scale, kWeights[1] * scale };

[numthreads(2, 1, 1)]
void CS(uint i : SV_GroupIndex) {
    Out[i] = kWeights[i] + kScaled[i];
}
