//@ test: run
//@ dispatch: 1
//@ buffer: Out = 8
// A struct copied from an array element past the end reads as zeros — the whole copy, not
// only the fields that happen to be zero on the stack. The JIT skipped the copy and left the
// destination's stack memory as it was (found by the generated differential tests: garbage
// like 0x11b34d90 where the interpreter read 0).
RWStructuredBuffer<float> Out;
struct S { float a; int3 b; float2 c; };

S make(float f) {
    S s;
    s.a = f; s.b = int3(1, 2, 3); s.c = float2(f, -f);
    return s;
}

[numthreads(1, 1, 1)]
void main() {
    // Fill the stack with values first, so that a skipped copy would show them.
    S warm = make(123.0);
    Out[7] = warm.a;
    S arr[3] = { make(1), make(2), make(3) };
    uint past = (uint)Out[6] + 3;   // 3: one past the end
    S pick = arr[past];
    Out[0] = pick.a;
    Out[1] = pick.b.x + pick.b.y + pick.b.z;
    Out[2] = pick.c.x;
    Out[3] = pick.c.y;
    S inRange = arr[past - 1];
    Out[4] = inRange.a;
    Out[5] = inRange.c.y;
}
//@ expect-buffer: Out = 0 0 0 0 3 -3 0 123
