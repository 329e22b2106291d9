//@ test: run
//@ dispatch: 1
//@ buffer: Out = 9
// Literal forms of engine code: swizzles of literals (`0.xxx`, `1.0.rrr`), hexadecimal floats
// (C99), D3D's `1.#INF`; and declarations DXC takes: forward struct declarations, unnamed
// parameters.
RWStructuredBuffer<float> Out;

struct Fwd;
struct Fwd { float x; };

float Second(float, float b) { return b; }

[shader("raygeneration")]
void RG() {
    float3 a = 2.xxx;
    float2 b = 1.5.rr;
    Fwd f = { 7 };
    Out[0] = a.x + a.y + a.z;
    Out[1] = b.x + b.y;
    Out[2] = 0x1.8p1f;
    Out[3] = 0x10p-4;
    Out[4] = 0x.8p0;
    Out[5] = isinf(1.#INF) ? 1 : 0;
    Out[6] = -1.#INF < 0 ? 1 : 0;
    Out[7] = Second(100, 3);
    Out[8] = f.x;
}
//@ expect-buffer: Out = 6 3 3 1 0.5 1 1 3 7
