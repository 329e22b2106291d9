//@ test: run
//@ dispatch: 1
//@ buffer: Out = 6
// A swizzle of a swizzle of a variable (`v.wwxz.ywzw`, and as a write mask `v.zyx.xz = …`) is
// one selection. It used to reach code generation as two steps: internal error E9000 (found
// by the generated differential tests).
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void main() {
    float4 v = float4(1, 2, 3, 4);
    float4 a = v.wwxz.ywzw;
    v.zyx.xz = float2(7, 8);
    Out[0] = a.x; Out[1] = a.y; Out[2] = a.z; Out[3] = a.w;
    Out[4] = v.x; Out[5] = v.z;
}
//@ expect-buffer: Out = 4 3 1 3 8 7
