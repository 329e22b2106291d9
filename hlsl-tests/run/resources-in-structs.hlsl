//@ test: run
//@ dispatch: 1
//@ buffer: Out = 5
// Resources in structs and locals (HLSL 2021): a field or local of resource type holds which
// binding it refers to, chosen at run time (the bindless style of engines: `r.tex =
// textures[NonUniformResourceIndex(i)]`, returned in a struct); methods and indexing on it go
// through an alias bound to that binding; an unassigned one is the null descriptor (reads 0).
// Such structs stay in private memory: buffers, constant buffers and payloads reject them
// (sema/resources-in-structs.hlsl).
/*@run
[textures."Tex[0]"]
width = 1
height = 1
data = [1.0]
[textures."Tex[1]"]
width = 2
height = 1
data = [10.0, 20.0]
[buffers.Vals]
data = [5.0, 6.0]
[samplers.S]
filter = "point"
*/
Texture2D<float> Tex[] : register(t0, space1);
StructuredBuffer<float> Vals;
SamplerState S;
RWStructuredBuffer<float> Out;
struct TexWithLod { Texture2D<float> tex; float lod; };
struct Src { StructuredBuffer<float> buf; uint n; };
TexWithLod Pick(uint i) {
    TexWithLod r;
    r.tex = Tex[NonUniformResourceIndex(i)];
    r.lod = 0;
    return r;
}
[numthreads(1,1,1)]
void CS(uint3 id : SV_DispatchThreadID) {
    TexWithLod a = Pick(id.x + 1);
    Out[0] = a.tex.SampleLevel(S, float2(0.75, 0.5), a.lod);   // 20
    uint w, h;
    a.tex.GetDimensions(w, h);
    Out[1] = w;                                                // 2
    Texture2D<float> t = Tex[id.x];
    Out[2] = t.Load(int3(0, 0, 0));                            // 1
    Src s; s.buf = Vals; s.n = 2;
    Out[3] = s.buf[1] + s.n;                                   // 8
    TexWithLod none;
    none.lod = 0;
    Out[4] = none.tex.Load(int3(0, 0, 0)) + 7;                 // null: 0 + 7
}
//@ expect-buffer: Out = 20 2 1 8 7
