//@ test: run
//@ dispatch: 1
//@ buffer: Out = 6
// Unbounded resource arrays (`T name[]`, the bindless style) get their descriptor count from
// the run: `[resource_arrays]` names it (Params: 4), or it is one more than the highest element
// a binding key names (Tex: `Tex[2]` → 3 descriptors, on t0, t1, t2 of space1). Unbound
// elements and indices past the count select the null descriptor: reads give 0, writes are
// dropped; a constant index past the count is not a compile error, since the count is not part
// of the shader. `NonUniformResourceIndex` passes its index through.
/*@run
[resource_arrays]
Params = 4
[textures."Tex[0]"]
width = 1
height = 1
data = [1.0]
[textures."Tex[2]"]
width = 2
height = 1
data = [100.0, 200.0]
[buffers."Params[3]"]
data = [7.0, 8.0]
*/
Texture2D<float> Tex[] : register(t0, space1);
StructuredBuffer<float> Params[] : register(t0, space2);
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS() {
    float sum = 0;
    for (uint i = 0; i < 5; i++) {
        sum += Tex[NonUniformResourceIndex(i)].Load(int3(0, 0, 0));   // 1 + 0 + 100 + 0 + 0
    }
    Out[0] = sum;
    uint w, h;
    Tex[2].GetDimensions(w, h);
    Out[1] = w * 10 + h;                            // 21
    Out[2] = Tex[7].Load(int3(0, 0, 0));            // past the count: 0
    Out[3] = Params[3][1] + Params[0][0];           // 8 + unbound 0
    uint n, stride;
    Params[3].GetDimensions(n, stride);
    Out[4] = n;                                     // 2
    Out[5] = Params[(uint)Out[4] + 1][0];           // Params[3][0] = 7
}
//@ expect-buffer: Out = 101 21 0 8 2 7
