//@ test: run
//@ dispatch: 1
//@ buffer: Out = 11
//@ buffer: Raw = 16
// SM 6.2 templated byte-address access: `Load<T>`/`Store<T>` of vectors and of structs with
// arrays (C-like: 4-byte words, no padding, so S is 4 + 8 + 8 = 20 bytes at byte 40), mixed with
// untyped Load/asfloat; and multi-element matrix swizzles `_m00_m11` / `_13_22_31`, read and
// written (also with `+=`; the elements are written from one vector).
RWByteAddressBuffer Raw;
RWStructuredBuffer<float> Out;
struct S { float a; uint2 b; int c[2]; };

[numthreads(1, 1, 1)]
void CS() {
    Raw.Store<float4>(16, float4(1.5, 2.5, 3.5, 4.5));
    float4 v = Raw.Load<float4>(16);
    S s;
    s.a = 7.25;
    s.b = uint2(8, 9);
    s.c[0] = -1;
    s.c[1] = -2;
    Raw.Store<S>(40, s);
    S t = Raw.Load<S>(40);
    Out[0] = v.y;
    Out[1] = t.a;
    Out[2] = t.b.y;
    Out[3] = t.c[1];
    Out[4] = Raw.Load(44);              // s.b.x at 40 + 4
    Out[5] = asfloat(Raw.Load(20));     // v.y
    float3x3 m = float3x3(1, 2, 3, 4, 5, 6, 7, 8, 9);
    float2 d = m._m00_m11;              // (1, 5)
    float3 e = m._13_22_31;             // (3, 5, 7)
    Out[6] = d.x + 10 * d.y;
    Out[7] = e.x * 100 + e.y * 10 + e.z;
    float3x3 w = (float3x3)0;
    w._m00_m11_m22 = float3(1, 2, 3);
    w._12_21 = float2(5, 7);                // row 0 col 1, row 1 col 0
    w._m00_m11 += float2(10, 20);
    Out[8] = w[0][0] * 100 + w[1][1];       // 11, 22
    Out[9] = w[2][2];
    Out[10] = w[0][1] * 10 + w[1][0];
}
//@ expect-buffer: Out = 2.5 7.25 9 -2 8 2.5 51 357 1122 3 57
