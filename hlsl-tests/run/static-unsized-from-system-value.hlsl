//@ test: run
//@ dispatch: 3x1x1
// An unsized global `static` array whose initializer reads a system value: sized from its
// list, initialized in each invocation (sizing it used to panic in the stage bookkeeping).
RWStructuredBuffer<uint> Out;
static uint a[] = { DispatchRaysIndex().x * 10, 2 };

[shader("raygeneration")]
void RG() {
    Out[DispatchRaysIndex().x] = a[0] + a[1];
}
//@ buffer: Out = 3
//@ expect-buffer: Out = 2 12 22
