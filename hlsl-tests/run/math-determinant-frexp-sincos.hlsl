//@ test: run
//@ dispatch: 1
//@ buffer: Out = 16
// determinant (Laplace along the first row), sincos/modf/frexp with out arguments (written in
// order, x evaluated once), ldexp and faceforward (fact sheet §9.6). `z` is 0 at run time, so
// nothing folds away at compile time.
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    float z = id.x;
    Out[0] = determinant(float2x2(3, 8, 4, 6) + z);                        // 18 − 32
    Out[1] = determinant(float3x3(2, 0, 1, 1, 3, 2, 1, 1, 1) + z);         // singular
    Out[2] = determinant(float3x3(1, 2, 3, 0, 1, 4, 5, 6, 0) + z);         // 1
    Out[3] = determinant(float4x4(1, 2, 3, 4, 5, 6, 7, 8, 2, 6, 4, 8, 3, 1, 1, 2) + z);
    float s, c;
    sincos(0.5 + z, s, c);
    Out[4] = s;
    Out[5] = c;
    float ip;
    Out[6] = modf(-2.75 + z, ip);                                          // sign of x
    Out[7] = ip;
    float e;
    Out[8] = frexp(-12.0 + z, e);                                          // −0.75 · 2^4
    Out[9] = e;
    float2 e2;
    float2 m2 = frexp(float2(0.0, 1.0) + z, e2);                           // 0 → (0, 0); 1 = 0.5 · 2^1
    Out[10] = m2.x + 10 * e2.x;
    Out[11] = m2.y + 10 * e2.y;
    Out[12] = ldexp(3.0 + z, 4);
    Out[13] = ldexp(1.0 + z, -2);
    Out[14] = faceforward(float3(0, 0, 1), float3(0, 0, 1), float3(0, 0, 1) + z).z;   // dot ≥ 0: −n
    Out[15] = faceforward(float3(0, 0, 1), float3(0, 0, -1), float3(0, 0, 1) + z).z;  // dot < 0: n
}
//@ expect-buffer: Out = -14 0 1 72
//@ expect-buffer: Out = 0.4794255 0.8775826 -0.75 -2
//@ expect-buffer: Out = -0.75 4 0 10.5
//@ expect-buffer: Out = 48 0.25 -1 1 ~1e-6
