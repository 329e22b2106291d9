//@ test: run
//@ dispatch: 1x1x1
//@ buffer: Out = 16
// `[WaveSize(8)]` (SM 6.6) fixes a compute entry's wave size whatever `--wave-size` says (32
// by default here): 16 threads are two waves of 8.
RWStructuredBuffer<uint2> Out;

[numthreads(16, 1, 1)]
[WaveSize(8)]
void CS(uint gi : SV_GroupIndex) {
    Out[gi] = uint2(WaveGetLaneCount(), WaveActiveSum(1u));
}
//@ expect-buffer: Out = 8 8  8 8  8 8  8 8  8 8  8 8  8 8  8 8
//@ expect-buffer: Out = 8 8  8 8  8 8  8 8  8 8  8 8  8 8  8 8
