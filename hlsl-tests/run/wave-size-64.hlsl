//@ test: run
//@ dispatch: 16x8x1
//@ wave-size: 64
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
//@ expect-buffer: Out = 0 64 0 64  1 64 0 64  2 64 0 64  3 64 0 64  4 64 0 64  5 64 0 64  6 64 0 64  7 64 0 64
//@ expect-buffer: Out = 8 64 0 64  9 64 0 64  10 64 0 64  11 64 0 64  12 64 0 64  13 64 0 64  14 64 0 64  15 64 0 64
//@ expect-buffer: Out = 16 64 0 64  17 64 0 64  18 64 0 64  19 64 0 64  20 64 0 64  21 64 0 64  22 64 0 64  23 64 0 64
//@ expect-buffer: Out = 24 64 0 64  25 64 0 64  26 64 0 64  27 64 0 64  28 64 0 64  29 64 0 64  30 64 0 64  31 64 0 64
//@ expect-buffer: Out = 32 64 0 64  33 64 0 64  34 64 0 64  35 64 0 64  36 64 0 64  37 64 0 64  38 64 0 64  39 64 0 64
//@ expect-buffer: Out = 40 64 0 64  41 64 0 64  42 64 0 64  43 64 0 64  44 64 0 64  45 64 0 64  46 64 0 64  47 64 0 64
//@ expect-buffer: Out = 48 64 0 64  49 64 0 64  50 64 0 64  51 64 0 64  52 64 0 64  53 64 0 64  54 64 0 64  55 64 0 64
//@ expect-buffer: Out = 56 64 0 64  57 64 0 64  58 64 0 64  59 64 0 64  60 64 0 64  61 64 0 64  62 64 0 64  63 64 0 64
//@ expect-buffer: Out = 0 64 64 64  1 64 64 64  2 64 64 64  3 64 64 64  4 64 64 64  5 64 64 64  6 64 64 64  7 64 64 64
//@ expect-buffer: Out = 8 64 64 64  9 64 64 64  10 64 64 64  11 64 64 64  12 64 64 64  13 64 64 64  14 64 64 64  15 64 64 64
//@ expect-buffer: Out = 16 64 64 64  17 64 64 64  18 64 64 64  19 64 64 64  20 64 64 64  21 64 64 64  22 64 64 64  23 64 64 64
//@ expect-buffer: Out = 24 64 64 64  25 64 64 64  26 64 64 64  27 64 64 64  28 64 64 64  29 64 64 64  30 64 64 64  31 64 64 64
//@ expect-buffer: Out = 32 64 64 64  33 64 64 64  34 64 64 64  35 64 64 64  36 64 64 64  37 64 64 64  38 64 64 64  39 64 64 64
//@ expect-buffer: Out = 40 64 64 64  41 64 64 64  42 64 64 64  43 64 64 64  44 64 64 64  45 64 64 64  46 64 64 64  47 64 64 64
//@ expect-buffer: Out = 48 64 64 64  49 64 64 64  50 64 64 64  51 64 64 64  52 64 64 64  53 64 64 64  54 64 64 64  55 64 64 64
//@ expect-buffer: Out = 56 64 64 64  57 64 64 64  58 64 64 64  59 64 64 64  60 64 64 64  61 64 64 64  62 64 64 64  63 64 64 64
