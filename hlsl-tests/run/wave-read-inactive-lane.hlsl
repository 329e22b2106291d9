//@ test: run
//@ dispatch: 1x1x1
//@ wave-size: 8
// Reading a lane that is not active at the wave intrinsic is undefined in D3D (a GPU returns
// whatever the register held); here it stops the dispatch with the lanes that were active and
// the source line. Lanes 4..7 took the other branch.
RWStructuredBuffer<uint> Out;

[numthreads(8, 1, 1)]
void CS(uint gi : SV_GroupIndex) {
    uint v = 0;
    if (gi < 4) {
        v = WaveReadLaneAt(gi * 10, 6);
    }
    Out[gi] = v;
}
//@ expect-run-error: `WaveReadLaneAt` reads lane 6, which is not active here (active lanes: 0-3); D3D leaves the value undefined
