//@ test: run
//@ dispatch: 1
// Hidden buffer counters: ConsumeStructuredBuffer.Consume decrements the counter and reads the
// element at its new value (past the bottom it reads 0), AppendStructuredBuffer.Append writes
// at the old value and increments, RWStructuredBuffer.IncrementCounter returns the old value
// and DecrementCounter the new one. One group of 8 threads runs in SV_GroupIndex order, so the
// order is fixed; the run file sets Input's counter (5 elements to consume).
/*@run
[buffers.Input]
data = [5, 6, 7, 8, 9]
counter = 5
[buffers.Output]
count = 8
[buffers.Evens]
count = 8
[buffers.Seen]
count = 1
*/
ConsumeStructuredBuffer<uint> Input;
AppendStructuredBuffer<uint2> Output;
RWStructuredBuffer<uint> Evens;
RWStructuredBuffer<uint> Seen;

[numthreads(8, 1, 1)]
void CS(uint i : SV_GroupIndex) {
    uint v = Input.Consume();
    if (v != 0) {
        Output.Append(uint2(i, v));
    }
    if ((i & 1) == 0) {
        uint slot = Evens.IncrementCounter();
        Evens[slot] = i * 10;
    }
    if (i == 7) {
        Seen[0] = Evens.DecrementCounter();
    }
    uint n, stride;
    Output.GetDimensions(n, stride);
    if (i == 0) {
        Seen[0] = n * 100 + stride;
    }
}
//@ expect-buffer: Output = 0 9  1 8  2 7  3 6  4 5  0 0  0 0  0 0
//@ expect-buffer: Evens = 0 20 40 60 0 0 0 0
//@ expect-buffer: Seen = 3
//@ expect-counter: Output = 5
//@ expect-counter: Evens = 3
//@ expect-counter: Input = 4294967293
