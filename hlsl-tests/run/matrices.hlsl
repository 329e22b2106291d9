//@ test: run
//@ size: 6x1
// Matrices (fact sheet §9.1, §9.5): built row by row, `m[i]` is row i, `_m01`/`_12` elements,
// `mul(M, v)` is a column vector, `mul(v, M)` a row vector, `M * M` is componentwise,
// `(float2x2)m` the top-left block.
RWTexture2D<float4> outTex;

float3 apply(float3x3 m, float3 v) { return mul(m, v); }

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    float3x3 m = { 1, 2, 3, 4, 5, 6, 7, 8, 9 };
    float4 r = 0;
    if (x == 0) r = float4(apply(m, float3(1, 0, 0)), m._m21);
    else if (x == 1) r = float4(mul(float3(1, 0, 0), m), m._33);
    else if (x == 2) r = float4(transpose(m)[0], m[1].y);
    else if (x == 3) r = float4(mul(m, m)[0], (m * m)[2].z);
    else if (x == 4) {
        float2x2 t = (float2x2)m;
        float4x4 id = float4x4(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1);
        r = float4(t._m11, t[1].x, mul(id * 2, float4(1, 2, 3, 4)).zw);
    } else {
        float3x3 n = m;
        n[0] = float3(0, 0, 0);
        n._m12 += 10;
        r = float4(n[0].x, n[1].z, dot(mul(float2(1, 1), (float2x3)m), float3(1, 1, 1)), -m._m00);
    }
    outTex[DispatchRaysIndex().xy] = r;
}
//@ expect-pixel: 0 0 = 1 4 7 8
//@ expect-pixel: 1 0 = 1 2 3 9
//@ expect-pixel: 2 0 = 1 4 7 5
//@ expect-pixel: 3 0 = 30 36 42 81
//@ expect-pixel: 4 0 = 5 4 6 8
//@ expect-pixel: 5 0 = 0 16 21 -1
