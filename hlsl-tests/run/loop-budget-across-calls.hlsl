//@ test: run
//@ dispatch: 1
//@ loop-limit: 1000000
// The loop watchdog counts every iteration of a thread, across calls: an endless loop whose
// body calls a function that loops 10^5 times (fewer than the limit per call, so a per-call
// count never fired and this hung) is stopped after 10^6 iterations in all, naming the loop
// where the budget ran out.
RWStructuredBuffer<uint> Out;

uint Inner() {
    uint s = 0;
    for (uint k = 0; k < 100000; k++) {
        s += k & 3;
    }
    return s;
}

[numthreads(1, 1, 1)]
void CS() {
    uint s = 0;
    while (Out[1] == 0) {
        s += Inner();
    }
    Out[0] = s;
}
//@ expect-run-error: this dispatch thread ran more than 1000000 loop iterations (over all its loops, calls and shaders)
