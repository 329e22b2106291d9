//@ test: run
//@ dispatch: 16x8x1
//@ wave-size: 4
//@ buffer: Out = 128
// The same shader at two wave sizes (wave-size-4.hlsl and wave-size-64.hlsl): a ray-generation
// tile of 16×8 threads is split into waves of consecutive threads, row by row; each thread
// records its lane, the lane count and the first dispatch index of its wave.
RWStructuredBuffer<uint4> Out;

[shader("raygeneration")]
void RG() {
    uint2 p = DispatchRaysIndex().xy;
    uint linear = p.y * 16 + p.x;
    Out[linear] = uint4(WaveGetLaneIndex(), WaveGetLaneCount(), WaveReadLaneFirst(linear),
                        WaveActiveCountBits(true));
}
//@ expect-buffer: Out = 0 4 0 4  1 4 0 4  2 4 0 4  3 4 0 4  0 4 4 4  1 4 4 4  2 4 4 4  3 4 4 4
//@ expect-buffer: Out = 0 4 8 4  1 4 8 4  2 4 8 4  3 4 8 4  0 4 12 4  1 4 12 4  2 4 12 4  3 4 12 4
//@ expect-buffer: Out = 0 4 16 4  1 4 16 4  2 4 16 4  3 4 16 4  0 4 20 4  1 4 20 4  2 4 20 4  3 4 20 4
//@ expect-buffer: Out = 0 4 24 4  1 4 24 4  2 4 24 4  3 4 24 4  0 4 28 4  1 4 28 4  2 4 28 4  3 4 28 4
//@ expect-buffer: Out = 0 4 32 4  1 4 32 4  2 4 32 4  3 4 32 4  0 4 36 4  1 4 36 4  2 4 36 4  3 4 36 4
//@ expect-buffer: Out = 0 4 40 4  1 4 40 4  2 4 40 4  3 4 40 4  0 4 44 4  1 4 44 4  2 4 44 4  3 4 44 4
//@ expect-buffer: Out = 0 4 48 4  1 4 48 4  2 4 48 4  3 4 48 4  0 4 52 4  1 4 52 4  2 4 52 4  3 4 52 4
//@ expect-buffer: Out = 0 4 56 4  1 4 56 4  2 4 56 4  3 4 56 4  0 4 60 4  1 4 60 4  2 4 60 4  3 4 60 4
//@ expect-buffer: Out = 0 4 64 4  1 4 64 4  2 4 64 4  3 4 64 4  0 4 68 4  1 4 68 4  2 4 68 4  3 4 68 4
//@ expect-buffer: Out = 0 4 72 4  1 4 72 4  2 4 72 4  3 4 72 4  0 4 76 4  1 4 76 4  2 4 76 4  3 4 76 4
//@ expect-buffer: Out = 0 4 80 4  1 4 80 4  2 4 80 4  3 4 80 4  0 4 84 4  1 4 84 4  2 4 84 4  3 4 84 4
//@ expect-buffer: Out = 0 4 88 4  1 4 88 4  2 4 88 4  3 4 88 4  0 4 92 4  1 4 92 4  2 4 92 4  3 4 92 4
//@ expect-buffer: Out = 0 4 96 4  1 4 96 4  2 4 96 4  3 4 96 4  0 4 100 4  1 4 100 4  2 4 100 4  3 4 100 4
//@ expect-buffer: Out = 0 4 104 4  1 4 104 4  2 4 104 4  3 4 104 4  0 4 108 4  1 4 108 4  2 4 108 4  3 4 108 4
//@ expect-buffer: Out = 0 4 112 4  1 4 112 4  2 4 112 4  3 4 112 4  0 4 116 4  1 4 116 4  2 4 116 4  3 4 116 4
//@ expect-buffer: Out = 0 4 120 4  1 4 120 4  2 4 120 4  3 4 120 4  0 4 124 4  1 4 124 4  2 4 124 4  3 4 124 4
