//@ test: run
//@ dispatch: 1
//@ buffer: Out = 2
// A function called before its definition, through a prototype, runs the definition; the
// body sees the definition's parameter names, which may differ from the prototype's.
RWStructuredBuffer<float> Out;
float Twice(float x);
float Scaled(in float3 position, in uint primitive);
float UseIt() { return Twice(21); }
float Twice(float x) { return 2 * x; }
float Scaled(in float3 p, in uint kind) {
    switch (kind) {
    case 1: return p.y * 10;
    default: return p.x;
    }
}

[shader("raygeneration")]
void RG() {
    Out[0] = UseIt();
    Out[1] = Scaled(float3(1, 2, 3), 1);
}
//@ expect-buffer: Out = 42 20
