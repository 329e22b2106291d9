//@ test: run
//@ dispatch: 1
//@ buffer: Out = 14
// Matrices of 64-bit kinds (double2x3, int64_t2x2 …): constructors, rows and elements (also
// at run-time indices), element swizzles, componentwise arithmetic and negation, transpose,
// truncating casts and conversions to float matrices, parameters and returns, and `mul` in its
// matrix × vector, vector × matrix, matrix × matrix and dot forms (summed in order, in double).
RWStructuredBuffer<uint> Out;
double2x3 Flip(double2x3 m) { return -m; }

[numthreads(1, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    double2x3 m = double2x3(1, 2, 3, 4, 5, 6.5);
    Out[0] = (uint)(m[1][2] * 10);            // 65
    Out[1] = (uint)m._m01 + (uint)m._22 * 10; // 2 + 50
    m[0] = double3(7, 8, 9);
    Out[2] = (uint)(m[0].z);                  // 9
    double3x2 t = transpose(m);
    Out[3] = (uint)(t[2][0] * 10 + t[2][1]);  // 90 + 6.5 → 96
    double2x3 n = Flip(m) * 2 + m;            // −m
    Out[4] = (uint)(int)n[1][0];              // −4
    float2x3 f = (float2x3)m;
    Out[5] = (uint)(f[1][1] * 2);             // 10
    int64_t2x2 q = int64_t2x2(1, 2, 3, 4) * 5000000000;
    Out[6] = (uint)(q[1][1] / 1000000);       // 20000
    uint r = id.x + 1;
    Out[7] = (uint)m[r][r];                   // 5
    double2x2 small = (double2x2)m;
    Out[8] = (uint)(small[1][1] + small[0][0]);   // 5 + 7
    m._m10_m11 = double2(-1, -2);
    Out[9] = (uint)(int)(m[1].x + m[1].y);    // −3
    double2x3 a = double2x3(1, 2, 3, 4, 5, 6);
    double3 v = double3(1, 0.1l, 0.01l);
    double2 mv = mul(a, v);                   // (1.23, 4.56)
    Out[10] = (uint)((mv.y - 4.56l) * 1e15 + 1000) + (uint)(mv.x * 100) * 10000;   // exact: 1000 + 1230000
    Out[11] = (uint)dot((float3)mul(double2(1, 2), a), float3(1, 1, 1));   // 9 + 12 + 15
    double2x2 p = mul(a, transpose(a));       // [[14, 32], [32, 77]]
    Out[12] = (uint)(p[0][1] + p[1][1]);      // 109
    int64_t2 b = mul(int64_t2x2(1, 2, 3, 4), int64_t2(5000000000, 1));
    Out[13] = (uint)(b.y / 1000000);          // 15000000004 / 10^6
}
//@ expect-buffer: Out = 65 52 9 96 4294967292 10 20000 5 12 4294967293 1231000 36 109 15000
