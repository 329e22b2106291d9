//@ test: run
//@ dispatch: 8x1x1
//@ wave-size: 4
//@ buffer: Out = 8
//@ buffer: Iter = 8
// The scalarisation loop of engines (one value at a time, its lanes together): each pass takes
// the first active lane's key; the lanes with that key run the body together and leave, the
// rest go round again. Lanes meet only in the same iteration: the lanes that left in pass 1
// do not wait inside the loop body for those of pass 2, and all lanes meet again after the
// loop. Ray generation, waves of 4 consecutive threads; keys x % 3.
RWStructuredBuffer<uint> Out;
RWStructuredBuffer<uint> Iter;

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    uint key = x % 3;
    uint passes = 0;
    uint got = 0;
    for (;;) {
        uint first = WaveReadLaneFirst(key);
        passes++;
        if (first == key) {
            // The lanes of this key: how many, and the sum of their x.
            got = WaveActiveCountBits(true) * 100 + WaveActiveSum(x);
            break;
        }
    }
    Out[x] = got;
    Iter[x] = passes + 10 * WaveActiveCountBits(true);
}
// Wave 0 (x 0..3, keys 0 1 2 0): pass 1 takes key 0 (x 0, 3), pass 2 key 1, pass 3 key 2.
// Wave 1 (x 4..7, keys 1 2 0 1): key 1 (x 4, 7), then 2, then 0.
//@ expect-buffer: Out = 203 101 102 203  211 105 106 211
//@ expect-buffer: Iter = 41 42 43 41  41 42 43 41
