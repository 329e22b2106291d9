//@ test: run
//@ dispatch: 2x1x1
//@ wave-size: 4
//@ buffer: Prefix = 16
//@ buffer: Match = 16
// Exclusive prefix operations over the lanes below each lane, and partitions: a stream
// compaction (each kept thread writes at WavePrefixCountBits plus the wave's base), WaveMatch
// grouping lanes by value, and the WaveMultiPrefix* operations within those groups. Two
// groups of 8 threads: four waves of 4 lanes.
RWStructuredBuffer<uint4> Prefix;
RWStructuredBuffer<uint4> Match;
RWStructuredBuffer<uint> Compact;

[numthreads(8, 1, 1)]
void CS(uint3 dtid : SV_DispatchThreadID, uint gi : SV_GroupIndex) {
    uint i = dtid.x;
    uint v = i + 1;
    bool keep = (i % 3) != 1;
    Prefix[i] = uint4(WavePrefixSum(v), WavePrefixProduct(v), WavePrefixCountBits(keep),
                      WaveActiveCountBits(keep));
    if (keep) {
        uint base = (i / 4) * 4;
        Compact[base + WavePrefixCountBits(keep)] = i;
    }
    uint key = i % 2;
    uint4 m = WaveMatch(key);
    Match[i] = uint4(m.x, WaveMultiPrefixSum(v, m), WaveMultiPrefixCountBits(true, m),
                     WaveMultiPrefixBitOr(1u << (i % 4), m));
}
// Per wave of v = (1 2 3 4), (5 6 7 8), …: sums of the lanes below, products, kept lanes
// below (i % 3 != 1: threads 0 2 3 | 5 6 | 8 9 11 | 12 14 15), kept lanes in the wave.
//@ expect-buffer: Prefix = 0 1 0 3  1 1 1 3  3 2 1 3  6 6 2 3
//@ expect-buffer: Prefix = 0 1 0 2  5 5 0 2  11 30 1 2  18 210 2 2
//@ expect-buffer: Prefix = 0 1 0 3  9 9 1 3  19 90 2 3  30 990 2 3
//@ expect-buffer: Prefix = 0 1 0 3  13 13 1 3  27 182 1 3  42 2730 2 3
// The kept threads packed at the start of their wave's four slots.
//@ expect-buffer: Compact = 0 2 3 0  5 6 0 0  8 9 11 0  12 14 15 0
// WaveMatch by parity: lanes 0, 2 (0x5) and 1, 3 (0xA); within each: the v of the lower
// partner, 0 or 1 lanes below, the OR of the lower partner's bit.
//@ expect-buffer: Match = 5 0 0 0  10 0 0 0  5 1 1 1  10 2 1 2
//@ expect-buffer: Match = 5 0 0 0  10 0 0 0  5 5 1 1  10 6 1 2
//@ expect-buffer: Match = 5 0 0 0  10 0 0 0  5 9 1 1  10 10 1 2
//@ expect-buffer: Match = 5 0 0 0  10 0 0 0  5 13 1 1  10 14 1 2
