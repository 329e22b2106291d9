//@ test: run
//@ dispatch: 1
//@ buffer: Out = 4
// `fma` on double vectors, componentwise, each lane rounded once (a scalar argument splats):
// (1 + 2^-30)(1 - 2^-30) - 1 = -2^-60 exactly, which mad's two roundings lose to 0. It used to
// be E0211 (found by the generated differential tests).
RWStructuredBuffer<double> Out;

[numthreads(1, 1, 1)]
void main() {
    double e = 1.0 / 1073741824.0;   // 2^-30
    double2 a = double2(1 + e, 2);
    double2 b = double2(1 - e, 3);
    double2 r = fma(a, b, -1.0);
    Out[0] = r.x * 1152921504606846976.0;   // × 2^60: -1
    Out[1] = r.y;                           // 5
    double2 m = mad(a, b, -1.0);
    Out[2] = m.x;                           // 0
    Out[3] = m.y;                           // 5
}
//@ expect-buffer: Out = -1 5 0 5
