//@ test: check
// `static const` tables are read-only and need an initializer.
RWStructuredBuffer<float> Out;
static const float kTable[2] = { 1, 2 };
static const float kMissing[2];
//                 ^^^^^^^^ error[E0208]: `static const kMissing` needs an initializer

[numthreads(1, 1, 1)]
void CS() {
    kTable[0] = 3;
//  ^^^^^^^^^ error[E0206]: cannot assign to `kTable`: it is `static const`
    Out[0] = kTable[1];
}
