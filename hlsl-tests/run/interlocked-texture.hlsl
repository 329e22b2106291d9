//@ test: run
//@ dispatch: 2x2x1
// Interlocked operations on texels of integer RWTexture2Ds (fact sheet §9.7): a histogram of
// 16 threads into a 2×1 texture (sums 1 + 3 + … + 15 and 2 + 4 + … + 16), and an operation
// outside the texture that is dropped (its original value reads 0).
// interlocked-texture-max.hlsl checks InterlockedMax on an int texture.
RWTexture2D<uint> Bins;
RWStructuredBuffer<uint> Out;

[numthreads(2, 2, 1)]
void CS(uint3 id : SV_DispatchThreadID, uint gi : SV_GroupIndex) {
    uint linear = id.y * 4 + id.x;
    InterlockedAdd(Bins[uint2(linear % 2, 0)], 1 + linear);
    uint old;
    InterlockedOr(Bins[uint2(5, 5)], 1, old);
    if (linear == 0) {
        Out[0] = old;
    }
}
//@ buffer: Out = 1
//@ expect-pixel: 0 0 = 64
//@ expect-pixel: 1 0 = 72
//@ expect-buffer: Out = 0
