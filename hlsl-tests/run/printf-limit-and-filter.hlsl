//@ test: run
//@ dispatch: 4x1x1
//@ buffer: Out = 8
//@ threads: 2
//@ printf-limit: 3
// The log keeps the first `printf-limit` lines of the lowest threads (here thread 0's two and
// thread 1's first) and counts the rest, the same at any thread count; a compute thread is
// named by SV_DispatchThreadID.
RWStructuredBuffer<uint> Out;

[numthreads(2, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    printf("first of %u", id.x);
    printf("second of %u", id.x);
    Out[id.x] = id.x;
}
//@ expect-buffer: Out = 0 1 2 3 4 5 6 7
//@ expect-print: [0, 0, 0] CS: first of 0
//@ expect-print: [0, 0, 0] CS: second of 0
//@ expect-print: [1, 0, 0] CS: first of 1
//@ expect-print: … 13 more printf lines not kept (--printf-limit)
