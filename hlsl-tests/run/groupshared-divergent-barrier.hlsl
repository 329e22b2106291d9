//@ test: run
//@ dispatch: 1x1x1
// A synchronising barrier that not every thread of the group reaches (thread 2 returns
// first) is undefined on a GPU (it may hang); here the dispatch stops with an error naming both
// threads instead of waiting forever.
RWStructuredBuffer<uint> Out;

[numthreads(4, 1, 1)]
void CS(uint gi : SV_GroupIndex) {
    if (gi == 2) {
        return;
    }
    GroupMemoryBarrierWithGroupSync();
    Out[gi] = 1;
}
//@ expect-run-error: thread (0, 0, 0) of its group waits at a `GroupMemoryBarrierWithGroupSync`-style barrier that thread (2, 0, 0) never reaches
