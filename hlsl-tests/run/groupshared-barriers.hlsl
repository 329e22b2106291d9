//@ test: run
//@ dispatch: 2x1x1
//@ buffer: Sum = 2
// Thread-group memory and barriers: each thread of a 16-thread group writes its slot, then
// after GroupMemoryBarrierWithGroupSync reads the slot another thread wrote (run one after
// another, threads 0..7 would read zeros), and a tree reduction with a barrier inside the loop
// sums the group's values. Each group has its own memory: group 0 sums 1..16, group 1 17..32.
RWStructuredBuffer<uint> Sum;
RWStructuredBuffer<uint> Rev;
groupshared uint partial[16];
groupshared uint squares[16];

uint Mirror(uint gi) {
    // Helpers see the group's memory too.
    return squares[15 - gi];
}

[numthreads(16, 1, 1)]
void CS(uint3 dtid : SV_DispatchThreadID, uint3 gid : SV_GroupID, uint gi : SV_GroupIndex) {
    partial[gi] = dtid.x + 1;
    squares[gi] = gi * gi;
    GroupMemoryBarrierWithGroupSync();
    Rev[dtid.x] = Mirror(gi);
    [unroll]
    for (uint s = 8; s > 0; s >>= 1) {
        if (gi < s) {
            partial[gi] += partial[gi + s];
        }
        GroupMemoryBarrierWithGroupSync();
    }
    if (gi == 0) {
        Sum[gid.x] = partial[0];
    }
}
//@ expect-buffer: Sum = 136 392
//@ expect-buffer: Rev = 225 196 169 144 121 100 81 64 49 36 25 16 9 4 1 0
//@ expect-buffer: Rev = 225 196 169 144 121 100 81 64 49 36 25 16 9 4 1 0
