//@ test: run
//@ dispatch: 2x1x1
//@ loop-limit: 100000
// A watchdog against endless loops: each dispatch thread may run `--loop-limit` loop iterations
// (default 2^30; all its loops, calls and shaders together) before it is stopped with an error
// that names the loop's file and line; the threads not yet started are skipped, so a dispatch
// of endless loops ends at once. Pixel 0's 60000 iterations are within the limit; pixel 1 waits
// for a value nobody writes.
RWStructuredBuffer<uint> Out;

uint WaitFor(uint x) {
    uint spins = 0;
    while (Out[3] != x) {
        spins++;
    }
    return spins;
}

[shader("raygeneration")]
void RG() {
    uint i = DispatchRaysIndex().x;
    uint s = 0;
    for (uint k = 0; k < 60000; k++) {
        s += k & 1;
    }
    Out[i] = s;
    if (i == 1) {
        Out[2] = WaitFor(7);
    }
}
//@ expect-run-error: shader fault at DispatchRaysIndex (1, 0, 0): raygeneration shader `RG`: this dispatch thread ran more than 100000 loop iterations (over all its loops, calls and shaders): an endless loop?
