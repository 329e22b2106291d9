//@ test: run
//@ dispatch: 2x1x1
//@ buffer: Hist = 10
// Interlocked* on groupshared memory: a per-group histogram of gi² + group (mod 4) over 8×2
// threads, and a per-group total of SV_GroupIndex with the original values returned. Group 0's
// values are 0,1,0,1,… (bins 8 8 0 0), group 1's 1,2,1,2,… (bins 0 8 8 0); each total is 120
// (the memory is per group: a shared copy would give 240). AllMemoryBarrierWithGroupSync and
// DeviceMemoryBarrierWithGroupSync synchronise like GroupMemoryBarrierWithGroupSync.
RWStructuredBuffer<uint> Hist;
RWStructuredBuffer<uint> Seen;
struct Counters {
    uint bins[4];
    uint total;
};
groupshared Counters c;

void Count(uint v) {
    InterlockedAdd(c.bins[v & 3], 1);
}

[numthreads(8, 2, 1)]
void CS(uint3 gid : SV_GroupID, uint gi : SV_GroupIndex, uint3 dtid : SV_DispatchThreadID) {
    if (gi < 4) {
        c.bins[gi] = 0;
    }
    if (gi == 0) {
        c.total = 0;
    }
    AllMemoryBarrierWithGroupSync();
    Count(gi * gi + gid.x);
    uint before;
    InterlockedAdd(c.total, gi, before);
    DeviceMemoryBarrierWithGroupSync();
    if (gi < 4) {
        Hist[gid.x * 5 + gi] = c.bins[gi];
    }
    if (gi == 0) {
        Hist[gid.x * 5 + 4] = c.total;
    }
    // Threads run in SV_GroupIndex order between barriers: each saw the sum of those before.
    Seen[gid.x * 16 + gi] = before;
}
//@ expect-buffer: Hist = 8 8 0 0 120   0 8 8 0 120
//@ expect-buffer: Seen = 0 0 1 3 6 10 15 21 28 36 45 55 66 78 91 105
//@ expect-buffer: Seen = 0 0 1 3 6 10 15 21 28 36 45 55 66 78 91 105
