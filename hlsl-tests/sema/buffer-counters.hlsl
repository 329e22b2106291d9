//@ test: check
// Stream buffers are used through their counter only, and each counter method belongs to its
// buffer kind.
AppendStructuredBuffer<float> Queue;
ConsumeStructuredBuffer<float> Work;
RWStructuredBuffer<float> Out;
StructuredBuffer<float> In;

[numthreads(1, 1, 1)]
void CS() {
    Queue.Append(1.0);
    float w = Work.Consume();
    Out[Out.IncrementCounter()] = w;
    float x = Queue[0];
//            ^^^^^^^^ error[E0231]: `AppendStructuredBuffer<float>` is not indexed: its elements go through `Append` and `Consume`
    Out.Append(2.0);
//      ^^^^^^ error[E0223]: `RWStructuredBuffer<float>` has no method `Append`
//      = `IncrementCounter`/`DecrementCounter` are RWStructuredBuffer's, `Append` AppendStructuredBuffer's, `Consume` ConsumeStructuredBuffer's
    uint n = In.IncrementCounter();
//              ^^^^^^^^^^^^^^^^ error[E0223]: `StructuredBuffer<float>` has no method `IncrementCounter`
//              = `IncrementCounter`/`DecrementCounter` are RWStructuredBuffer's, `Append` AppendStructuredBuffer's, `Consume` ConsumeStructuredBuffer's
    Queue.Append(x + n);
}
