//@ test: run
//@ dispatch: 2x1x1
//@ wave-size: 8
//@ buffer: Branch = 16
//@ buffer: Calls = 16
//@ buffer: After = 16
// Divergent lanes: the active set of a wave intrinsic is the lanes that reach it together.
// The two sides of an `if` are separate sets; one function called from both sides meets
// separately per call; lanes that returned early are not active afterwards; a `switch` splits
// by case. Compute, two groups of 8 threads, one wave each.
RWStructuredBuffer<uint> Branch;
RWStructuredBuffer<uint> Calls;
RWStructuredBuffer<uint> After;

uint CountHere() {
    return WaveActiveCountBits(true);
}

uint Sum(uint v) {
    return WaveActiveSum(v);
}

[numthreads(8, 1, 1)]
void CS(uint3 dtid : SV_DispatchThreadID, uint gi : SV_GroupIndex) {
    uint i = dtid.x;
    uint b;
    if (gi < 3) {
        b = WaveActiveSum(gi) + 100 * CountHere();
    } else {
        b = WaveActiveSum(gi) + 1000 * CountHere();
    }
    Branch[i] = b;
    uint c = 0;
    switch (gi % 3) {
    case 0:
        c = Sum(1);
        break;
    case 1:
        c = Sum(10);
        break;
    default:
        c = Sum(100) + WaveIsFirstLane();
        break;
    }
    Calls[i] = c;
    if (gi == 6) {
        After[i] = 99;
        return;
    }
    // Lanes 0..5 and 7: WaveIsFirstLane is lane 0, lane 7 reads its left neighbour's value 5.
    After[i] = WaveActiveCountBits(true) * 10 + WaveReadLaneAt(gi, gi == 7 ? 5 : gi);
}
// Lanes 0..2: sum 3, 3 lanes; lanes 3..7: sum 25, 5 lanes.
//@ expect-buffer: Branch = 303 303 303 5025 5025 5025 5025 5025
//@ expect-buffer: Branch = 303 303 303 5025 5025 5025 5025 5025
// gi % 3 = 0 (lanes 0 3 6), 1 (1 4 7), 2 (2 5, lane 2 first).
//@ expect-buffer: Calls = 3 30 201 3 30 200 3 30
//@ expect-buffer: Calls = 3 30 201 3 30 200 3 30
//@ expect-buffer: After = 70 71 72 73 74 75 99 75
//@ expect-buffer: After = 70 71 72 73 74 75 99 75
