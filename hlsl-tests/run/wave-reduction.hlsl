//@ test: run
//@ dispatch: 1x1x1
//@ wave-size: 8
//@ buffer: Sums = 12
//@ buffer: Bits = 12
//@ buffer: Floats = 12
// Reductions over the active lanes of a wave: a 12-thread group at `--wave-size 8` is two
// waves, lanes 0..7 and a partial wave of lanes 0..3 (threads 8..11). Each reduction sees only
// its own wave. Integer, float and vector operands; ballots count lanes, not threads.
RWStructuredBuffer<uint4> Sums;
RWStructuredBuffer<uint4> Bits;
RWStructuredBuffer<float4> Floats;

[numthreads(12, 1, 1)]
void CS(uint gi : SV_GroupIndex) {
    uint v = gi + 1;
    Sums[gi] = uint4(WaveActiveSum(v), WaveActiveProduct(v), WaveActiveMin(v), WaveActiveMax(v));
    uint4 ballot = WaveActiveBallot(gi % 2 == 0);
    Bits[gi] = uint4(WaveActiveBitOr(1u << gi), WaveActiveBitXor(v), ballot.x,
                     WaveActiveCountBits(gi < 10) * 100 + WaveActiveAllTrue(gi < 10) * 10
                     + WaveActiveAnyTrue(gi == 9));
    float2 f = float2(gi, -0.5 * gi);
    float2 s = WaveActiveSum(f);
    int m = WaveActiveMin(int(gi) - 5);
    Floats[gi] = float4(s, m, WaveReadLaneFirst(f.y) + WaveReadLaneAt(gi, 2) * 1000);
}
// Wave 0 (threads 0..7, v = 1..8): sum 36, product 40320, min 1, max 8; wave 1 (v = 9..12):
// sum 42, product 11880, min 9, max 12.
//@ expect-buffer: Sums = 36 40320 1 8  36 40320 1 8  36 40320 1 8  36 40320 1 8
//@ expect-buffer: Sums = 36 40320 1 8  36 40320 1 8  36 40320 1 8  36 40320 1 8
//@ expect-buffer: Sums = 42 11880 9 12  42 11880 9 12  42 11880 9 12  42 11880 9 12
// Bits: OR of 1<<gi (0xFF, 0xF00), XOR of v (1^..^8 = 8, 9^10^11^12 = 4), the ballot of even
// threads by lane (0x55, lanes 0 and 2 of wave 1: 0x5), then count/all/any of the conditions
// (wave 0: 8 lanes below 10, all true, none is 9; wave 1: 2 lanes, not all, one is 9).
//@ expect-buffer: Bits = 255 8 85 810  255 8 85 810  255 8 85 810  255 8 85 810
//@ expect-buffer: Bits = 255 8 85 810  255 8 85 810  255 8 85 810  255 8 85 810
//@ expect-buffer: Bits = 3840 4 5 201  3840 4 5 201  3840 4 5 201  3840 4 5 201
// Floats: sum of (gi, -gi/2) (28, -14; 38, -19), min of gi - 5 (-5; 3), and lane 0's f.y
// (0; -4) plus 1000 × the gi of lane 2 (2; 10).
//@ expect-buffer: Floats = 28 -14 -5 2000  28 -14 -5 2000  28 -14 -5 2000  28 -14 -5 2000
//@ expect-buffer: Floats = 28 -14 -5 2000  28 -14 -5 2000  28 -14 -5 2000  28 -14 -5 2000
//@ expect-buffer: Floats = 38 -19 3 9996  38 -19 3 9996  38 -19 3 9996  38 -19 3 9996
