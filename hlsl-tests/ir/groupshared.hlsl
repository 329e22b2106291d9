//@ test: ir
// Thread-group memory in the IR: a `groupshared` global at its offset in the group's block,
// and the barrier statement with its modes (`device` orders buffer accesses too, `group_sync`
// waits for the group).
RWStructuredBuffer<uint> Out;
groupshared uint counts[8];
groupshared float4 last;

[numthreads(8, 1, 1)]
void CS(uint gi : SV_GroupIndex) {
    counts[gi] = gi;
    GroupMemoryBarrier();
    InterlockedAdd(counts[0], 1);
    GroupMemoryBarrierWithGroupSync();
    AllMemoryBarrierWithGroupSync();
    Out[gi] = counts[7 - gi];
}
