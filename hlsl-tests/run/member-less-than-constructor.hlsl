//@ test: run
//@ dispatch: 1
//@ buffer: Out = 3
// `v.zy < float2(…)` compares: a `<` after `.name` opens template arguments only when they
// close with `>` and a call (`buf.Load<float4>(0)`). It used to be a syntax error (found by
// the generated differential tests).
RWStructuredBuffer<float> Out;
/*@run
[buffers.B]
data = [1075838976, 0, 0, 0]  # 2.5 as bits
*/
ByteAddressBuffer B;

[numthreads(1, 1, 1)]
void main() {
    float4 v = float4(1, 2, 3, 4);
    bool2 a = v.zy < float2(5, 1);
    float4 w = B.Load<float4>(0);
    Out[0] = a.x; Out[1] = a.y; Out[2] = w.x;
}
//@ expect-buffer: Out = 1 0 2.5
