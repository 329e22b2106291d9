//@ test: run
//@ dispatch: 1
//@ buffer: Out = 20
// Vectors of 64-bit kinds (double2–4, int64_t2–4, uint64_t2–4): constructors, swizzles and
// write masks, componentwise arithmetic and comparisons, conversions to 32-bit vectors, `inout`
// and `out` parameters, returns, struct fields and arrays, run-time component indexing, and the
// intrinsics defined on them (max, sign, any/all, select; float-only intrinsics convert to
// float). They live in memory (8 bytes a lane) instead of 128-bit registers.
RWStructuredBuffer<uint> Out;
struct P { double3 pos; uint id; };
double3 Twice(double3 v) { return v * 2; }
void Scale(inout double3 v, out int64_t2 w, double k) { v *= k; w = int64_t2(-1, 5000000000); }

[numthreads(1, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    double3 a = double3(1.0l, 2.5, 0.1);
    double3 b = a.zyx + 1;
    b.y = 7;
    b.xz *= 2;
    Out[0] = (uint)(b.x * 10);          // (0.1 + 1) · 2 · 10 = 22
    Out[1] = (uint)b.y;                 // 7
    Out[2] = (uint)b.z;                 // (1 + 1) · 2 = 4
    uint64_t2 u = uint64_t2(0xFFFFFFFFu, 5);
    u += 1;
    Out[3] = (uint)(u.x >> 32) + (uint)u.y * 10;   // 1 + 60
    bool3 lt = a < double3(2, 2, 2);
    Out[4] = (uint)lt.x + 2 * (uint)lt.y + 4 * (uint)lt.z;   // 1 + 0 + 4
    float3 f = (float3)Twice(a);
    Out[5] = (uint)(f.y * 10);          // 50
    P p;
    p.pos = a;
    p.id = 3;
    double3 arr[2] = { a, b };
    Out[6] = (uint)(arr[1].y + p.pos.y * 2 + p.id);   // 7 + 5 + 3
    double3 m = max(a, double3(2, 2, 2));
    Out[7] = (uint)(m.x + m.y + m.z);   // 2 + 2.5 + 2 → 6
    int3 s = sign(a - 2);
    Out[8] = (uint)(s.x + 2 + (s.y + 2) * 10 + (s.z + 2) * 100);   // −1, 1, −1 → 131
    Out[9] = any(a > 2) ? 1 : 0;        // 1
    double3 sel = select(lt, a, -a);
    Out[10] = (uint)(int)(sel.y * 10);  // −25
    int64_t3 i3 = int64_t3(-1, 2, 3) * 3;
    Out[11] = (uint)(int)i3.x;          // −3
    double2 e2 = double2(1, 2) / 4;
    Out[12] = (uint)(e2.y * 100);       // 50
    double4 d4 = double4(a, 4);
    Out[13] = (uint)dot((float4)d4, float4(10, 10, 10, 10));   // (1 + 2.5 + 0.1 + 4) · 10 = 76
    double3 c = double3(1, 2, 3);
    uint k = id.x + 2;
    Out[14] = (uint)c[k];               // 3
    c[k - 1] = 9;
    Out[15] = (uint)c.y;                // 9
    int64_t2 w;
    Scale(c, w, 0.5);
    Out[16] = (uint)(c.x * 10) + (uint)(w.y / 1000);   // 5 + 5000000
    Out[17] = (uint)all(c == double3(0.5, 4.5, 1.5));  // 1
    Out[18] = (uint)length((float3)(c * 0 + 3));       // √27 → 5
    uint64_t2 big = uint64_t2(1, 2) << 40;
    Out[19] = (uint)(big.y >> 32);      // 512
}
//@ expect-buffer: Out = 22 7 4 61 5 50 15 6 131 1 4294967271 4294967293 50 76 3 9 5000005 1 5 512
