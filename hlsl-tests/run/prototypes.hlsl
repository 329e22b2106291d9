//@ test: run
//@ dispatch: 1
//@ buffer: Out = 1
// A function called before its definition, through a prototype, runs the definition.
RWStructuredBuffer<float> Out;
float Twice(float x);
float UseIt() { return Twice(21); }
float Twice(float x) { return 2 * x; }

[shader("raygeneration")]
void RG() { Out[0] = UseIt(); }
//@ expect-buffer: Out = 42
