//@ test: run
//@ dispatch: 1
//@ buffer: Out = 4
// A struct array element past the end passed as an `in` argument reads as zeros, and as an
// `out` argument is not written back. The JIT used to read and overwrite element 0 (found by
// the interpreter, which disagreed: 1 and 3 instead of 5 and 0).
RWStructuredBuffer<float> Out;
struct S { float a; float b; };
void set(out S s) { s.a = 1; s.b = 2; }
float get(S s) { return s.a + s.b; }

[numthreads(1, 1, 1)]
void main() {
    S arr[2];
    arr[0].a = 5; arr[0].b = 6; arr[1].a = 7; arr[1].b = 8;
    uint i = (uint)Out[3] + 5;
    set(arr[i]);
    Out[0] = arr[0].a;
    Out[1] = get(arr[i]);
    set(arr[1]);
    Out[2] = get(arr[1]);
}
//@ expect-buffer: Out = 5 0 3 0
