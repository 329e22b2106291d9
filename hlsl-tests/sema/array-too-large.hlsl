//@ test: check
// Arrays past 2^28 bytes are an error, not a 32-bit size overflow (a panic), and initializer
// lists past 2^20 values are an error counted from the type, not one IR place per element
// (a 4-million-element list took a gigabyte to reject).
static const float huge[2147483648] = { 1, 2, 3 };
//                 ^^^^ error[E0204]: an array of 2147483648 elements of 4 bytes is too large (8589934592 bytes; the limit is 2^28)
static const float big[4000000] = { 1, 2, 3 };
//                                ^^^^^^^^^^^ error[E0233]: `float[4000000]` has 4000000 values to initialize; an initializer list may set at most 2^20 (a table that large belongs in a buffer)
RWStructuredBuffer<float> Out;

void Take(float a[1 << 27][4]) {}
//              ^ error[E0204]: an array of 134217728 elements of 16 bytes is too large (2147483648 bytes; the limit is 2^28)

[numthreads(1, 1, 1)]
void CS() {
    Out[0] = big[(uint)Out[1]];
}
