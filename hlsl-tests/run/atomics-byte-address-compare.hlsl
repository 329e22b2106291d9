//@ test: run
//@ dispatch: 1
//@ buffer: B = 4
//@ buffer: C = 5
//@ buffer: S = 1
// Atomics on RWByteAddressBuffer words (`InterlockedAdd/Max/…(byteOffset, value[, out
// original])`, `InterlockedCompareExchange(offset, compare, value, out original)`,
// `InterlockedCompareStore(offset, compare, value)`; out of range: nothing happens) and the
// free `InterlockedCompareExchange`/`InterlockedCompareStore` on buffer elements. The four
// threads of the group run in order, so the first compare-exchange wins (deterministic).
RWByteAddressBuffer B;
RWStructuredBuffer<uint> C;
RWStructuredBuffer<int> S;
[numthreads(4,1,1)]
void CS(uint3 id : SV_DispatchThreadID) {
    uint old;
    B.InterlockedAdd(0, 1, old);
    B.InterlockedMax(4, id.x * 10);
    uint cmp;
    B.InterlockedCompareExchange(8, 0, 7 + id.x, cmp);
    B.InterlockedCompareStore(12, 0, 5);
    B.InterlockedAdd(4096, 1);               // out of range: nothing
    uint prev;
    InterlockedCompareExchange(C[0], 0, 42, prev);
    InterlockedCompareStore(S[0], 0, -3);
    C[1 + id.x] = old;
}
//@ expect-buffer: B = 4 30 7 5
//@ expect-buffer: C = 42 0 1 2 3
//@ expect-buffer: S = -3
