//@ test: run
//@ dispatch: 1x1x1
// HLSL 2021 evaluates `&&`, `||` and `?:` lazily on scalars: the right operand of `&&` runs only
// when the left is true, of `||` only when it is false, and `?:` runs only the chosen operand.
// Bump() counts its calls in a static, so the counts show which operands ran.
RWStructuredBuffer<int> Out;

static int calls = 0;

bool Bump(bool r) {
    calls += 1;
    return r;
}

int Count(int v) {
    calls += 10;
    return v;
}

[numthreads(1, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    int zero = (int)id.x;
    bool a = (zero == 1) && Bump(true);      // not called
    bool b = (zero == 0) && Bump(true);      // called: 1
    bool c = (zero == 0) || Bump(false);     // not called
    bool d = (zero == 1) || Bump(false);     // called: 2
    Out[0] = calls;
    int e = zero == 0 ? Count(7) : Count(8); // one call: 12
    Out[1] = calls;
    Out[2] = e;
    Out[3] = (int)a + 2 * (int)b + 4 * (int)c + 8 * (int)d;
    // Nested: the inner `&&` is skipped with the outer `||` decided.
    bool f = (zero == 0) || (Bump(true) && Bump(true));
    Out[4] = calls * 10 + (int)f;
    // Loop conditions re-run their lazy operands each iteration.
    calls = 0;
    int i = zero;
    while (i < 3 && Bump(true)) { i++; }
    Out[5] = calls;                          // 3
    int j = 0;
    for (; j < 5 && Bump(j < 2); j++) { }
    Out[6] = calls * 10 + j;                 // 6 calls, j = 2
    int k = 0;
    do { k++; } while (k < 2 || Bump(false));
    Out[7] = calls;                          // 7: only k = 2 calls
}
//@ buffer: Out = 8
//@ expect-buffer: Out = 2 12 7 6 121 3 62 7
