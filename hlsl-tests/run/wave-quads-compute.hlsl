//@ test: run
//@ dispatch: 1x1x1
//@ wave-size: 8
//@ buffer: Out = 8
//@ buffer: Any = 8
// Quad operations in a compute shader (SM 6.6): a quad is lanes 4k..4k+3 of a wave. Each lane
// reads its X, Y and diagonal partners and quad lane 2; QuadAny/QuadAll (SM 6.7) reduce over
// the quad.
RWStructuredBuffer<uint4> Out;
RWStructuredBuffer<uint> Any;

[numthreads(8, 1, 1)]
void CS(uint gi : SV_GroupIndex) {
    uint v = gi * 10;
    Out[gi] = uint4(QuadReadAcrossX(v), QuadReadAcrossY(v), QuadReadAcrossDiagonal(v),
                    QuadReadLaneAt(v, 2));
    Any[gi] = QuadAny(gi == 1) * 10 + QuadAll(gi != 6);
}
//@ expect-buffer: Out = 10 20 30 20  0 30 20 20  30 0 10 20  20 10 0 20
//@ expect-buffer: Out = 50 60 70 60  40 70 60 60  70 40 50 60  60 50 40 60
//@ expect-buffer: Any = 11 11 11 11 0 0 0 0
