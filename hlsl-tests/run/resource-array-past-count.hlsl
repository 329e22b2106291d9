//@ test: run
//@ dispatch: 1
// Elements of a resource array past its descriptor count, and resources with no data, read 0
// on every load path: scalar and vector elements of `StructuredBuffer<T> P[]` (whose loads are
// branchless, so a null descriptor must point at readable zeros — this used to be a SIGSEGV),
// `Load`, a struct element, an unbound constant buffer's field and an empty bound buffer.
/*@run
[buffers."P[0]"]
data = [1.0, 2.0, 3.0, 4.0]
[buffers."P[1]"]
data = [5.0, 6.0, 7.0, 8.0]
[buffers.Empty]
data = []
[buffers.Out]
count = 8
*/
struct S { float a; float3 b; };
StructuredBuffer<float> P[] : register(t0, space1);
StructuredBuffer<float4> V[] : register(t0, space2);
StructuredBuffer<S> Q[] : register(t0, space3);
StructuredBuffer<float> Empty;
cbuffer Unbound { float4 far[64]; };
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    uint i = id.x;                 // 0, not a constant
    Out[0] = P[i + 1][2];          // in range: 7
    Out[1] = P[i + 5][0];          // past the 2 descriptors
    Out[2] = P[NonUniformResourceIndex(i + 7)].Load(3);
    Out[3] = V[i + 3][1].w;
    Out[4] = Q[i + 9][0].b.z;
    Out[5] = Empty[i];
    Out[6] = far[63 - i].w;
    Out[7] = P[i][3];              // in range: 4
}
//@ expect-buffer: Out = 7 0 0 0 0 0 0 4
