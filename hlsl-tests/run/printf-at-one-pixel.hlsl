//@ test: run
//@ dispatch: 3x2x1
//@ printf-at: 2,1
// `--printf-at X,Y` keeps the log of one pixel: the other threads' printf calls are skipped.
RWStructuredBuffer<uint> Out;

[shader("raygeneration")]
void RG() {
    uint2 i = DispatchRaysIndex().xy;
    uint k = i.y * 3 + i.x;
    printf("k=%u", k);
    Out[k] = k;
}
//@ expect-buffer: Out = 0 1 2 3 4 5
//@ expect-print: [2, 1, 0] RG: k=5
