//@ test: run
//@ dispatch: 8x1x1
//@ buffer: First = 8
//@ buffer: Second = 8
//@ buffer: Counters = 2
//@ reorder-visible: yes
//@ expect-reorders: 16
// dx::MaybeReorderThread(hint, bits) sorts by the hint alone, and the sort is stable and
// lasts: the first reorder point (hint 7 - x, 3 bits) reverses the eight threads; at the
// second (hint x, 1 bit: even before odd) equal keys keep the reversed order, so the threads
// go on as 6 4 2 0 7 5 3 1. An atomic counter after each point shows the order.
RWStructuredBuffer<uint> First;
RWStructuredBuffer<uint> Second;
RWStructuredBuffer<uint> Counters;

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    uint slot;
    dx::MaybeReorderThread(7 - x, 3);
    InterlockedAdd(Counters[0], 1, slot);
    First[x] = slot;
    dx::MaybeReorderThread(x, 1);
    InterlockedAdd(Counters[1], 1, slot);
    Second[x] = slot;
}
//@ expect-buffer: First = 7 6 5 4 3 2 1 0
//@ expect-buffer: Second = 3 7 2 6 1 5 0 4
//@ expect-buffer: Counters = 8 8
