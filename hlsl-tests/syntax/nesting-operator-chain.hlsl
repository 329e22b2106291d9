//@ test: check
// A sum of 2^13 = 8192 terms (macro-built) would nest the syntax tree 8192 deep and overflow
// the stack of the passes that recurse over it; it is an E0005 at the operator that crosses
// the limit instead.
#define A1(x) x + x
#define A2(x) A1(x) + A1(x)
#define A3(x) A2(x) + A2(x)
#define A4(x) A3(x) + A3(x)
#define A5(x) A4(x) + A4(x)
#define A6(x) A5(x) + A5(x)
#define A7(x) A6(x) + A6(x)
#define A8(x) A7(x) + A7(x)
#define A9(x) A8(x) + A8(x)
#define A10(x) A9(x) + A9(x)
#define A11(x) A10(x) + A10(x)
#define A12(x) A11(x) + A11(x)
#define A13(x) A12(x) + A12(x)
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS() {
    float x = Out[1];
    Out[0] = A13(x);
//           ^^^^^^ error[E0005]: expression or statement nested more than 1024 levels deep
}
