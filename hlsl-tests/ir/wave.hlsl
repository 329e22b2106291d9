//@ test: ir
// Wave intrinsics are statements (they synchronise the lanes of a wave): each writes a local
// that the expression reads, with its value operand and its lane index or mask.
RWStructuredBuffer<float> Out;

[numthreads(32, 1, 1)]
[WaveSize(16, 64)]
void CS(uint gi : SV_GroupIndex) {
    uint4 m = WaveMatch(gi & 3);
    Out[gi] = WaveActiveSum(float(gi)) + WaveReadLaneAt(gi, 3) + WaveMultiPrefixCountBits(gi > 4, m);
}
