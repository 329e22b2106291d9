//@ test: run
//@ dispatch: 2x1x1
//@ wave-size: 16
//@ buffer: Total = 2
// The usual two-level reduction: each wave sums its lanes, its first lane stores the sum in
// groupshared memory, a barrier, then the first wave sums the per-wave sums. A group of 64
// threads at `--wave-size 16` is four waves; barriers and wave intrinsics meet in one
// schedule.
RWStructuredBuffer<uint> Total;
groupshared uint perWave[4];

[numthreads(64, 1, 1)]
void CS(uint3 gid : SV_GroupID, uint gi : SV_GroupIndex) {
    uint v = gid.x * 64 + gi;
    uint s = WaveActiveSum(v);
    if (WaveIsFirstLane()) {
        perWave[gi / WaveGetLaneCount()] = s;
    }
    GroupMemoryBarrierWithGroupSync();
    if (gi < 16) {
        uint t = WaveActiveSum(gi < 4 ? perWave[gi] : 0);
        if (gi == 0) {
            Total[gid.x] = t;
        }
    }
}
// 0 + … + 63 = 2016; 64 + … + 127 = 6112.
//@ expect-buffer: Total = 2016 6112
