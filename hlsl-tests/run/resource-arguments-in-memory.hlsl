//@ test: run
//@ dispatch: 1
//@ buffer: Out = 3
// A resource parameter takes a binding the caller holds in memory (a local, a run-time array
// element), not only a global binding: engines pass `Texture2D t = GetTexture(i)` along.
/*@run
[textures."Texs[0]"]
width = 1
height = 1
data = [10, 0, 0, 0]
[textures."Texs[1]"]
width = 1
height = 1
data = [20, 0, 0, 0]
[textures."Texs[2]"]
width = 1
height = 1
data = [30, 0, 0, 0]
*/
Texture2D<float4> Texs[3];
RWStructuredBuffer<float> Out;

float Read(Texture2D<float4> t, int2 p) { return t.Load(int3(p, 0)).x; }

[shader("raygeneration")]
void RG() {
    uint i = DispatchRaysIndex().x;
    Texture2D<float4> local = Texs[i];
    Out[0] = Read(local, int2(0, 0));
    Out[1] = Read(Texs[i + 1], int2(0, 0));
    Out[2] = Read(Texs[2], int2(0, 0));
}
//@ expect-buffer: Out = 10 20 30
