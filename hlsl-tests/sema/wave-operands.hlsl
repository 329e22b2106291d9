//@ test: check
// Wave intrinsics are typed from their row of the intrinsic table: the bit operations take
// integers, the arithmetic ones numbers (not bool), WaveReadLaneAt a lane index, the
// multi-prefix operations a uint4 mask; scalars and vectors only. `[WaveSize]` takes powers of
// two from 4 to 128, on compute shaders.
RWStructuredBuffer<float4> Out;
struct S { float a; };

[numthreads(8, 1, 1)]
[WaveSize(32)]
void Good(uint gi : SV_GroupIndex) {
    float4 v = WaveActiveSum(float4(gi, 1, 2, 3));
    bool2 same = WaveActiveAllEqual(v.xy);
    uint4 m = WaveMatch(gi);
    Out[gi] = v + WaveMultiPrefixProduct(v, m) + float(same.x) + WaveReadLaneAt(v, 1);
}

[numthreads(8, 1, 1)]
[WaveSize(3)]
//^^^^^^^^^^^^^ error[E0308]: invalid `WaveSize`
//= wave sizes are powers of two from 4 to 128, and min ≤ max
void BadSize(uint gi : SV_GroupIndex) {
    float f = WaveActiveBitOr(1.5);
//                            ^^^ error[E0220]: `WaveActiveBitOr` takes an integer scalar or vector
    bool b = WaveActiveSum(true);
//                         ^^^^ error[E0220]: `WaveActiveSum` takes a numeric scalar or vector
    S s = (S)0;
    S t = WaveReadLaneFirst(s);
//                          ^ error[E0220]: expected a scalar or vector value, found `S`
    uint u = WaveActiveCountBits(gi, 1);
//           ^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0234]: `WaveActiveCountBits` takes 1 argument, found 2
}

[shader("raygeneration")]
[WaveSize(32)]
//^^^^^^^^^^^^^^ error[E0308]: `WaveSize` applies to compute shaders, not to a raygeneration shader
void RG() {
    Out[0] = WaveActiveMax(1.0);
}
