//@ test: run
//@ dispatch: 1
//@ buffer: Out = 6
// A SamplerState returned by a function or held in a local is a sampling argument; a struct is
// filled from a vector by a functional or C-style cast (`Packed(asfloat(u))`, DXC's
// flattening), the way engines unpack vertices.
/*@run
[textures.Tex]
width = 2
height = 1
data = [1, 2, 3, 4,   5, 6, 7, 8]
[samplers.Point]
filter = "point"
address = "clamp"
*/
Texture2D<float4> Tex;
SamplerState Point;
RWStructuredBuffer<float> Out;

SamplerState PickSampler() { return Point; }

struct Packed { float2 uv; float a; uint flags; };

[shader("raygeneration")]
void RG() {
    SamplerState s = Point;
    Out[0] = Tex.SampleLevel(PickSampler(), float2(0.75, 0.5), 0).x;
    Out[1] = Tex.SampleLevel(s, float2(0.25, 0.5), 0).y;
    Packed p = Packed(asfloat(uint4(0x3f800000, 0x40000000, 0x40400000, 0x40800000)));
    Out[2] = p.uv.x + p.uv.y;
    Out[3] = p.a;
    Out[4] = p.flags;
    Packed q = (Packed)float4(9, 8, 7, 6);
    Out[5] = q.uv.y;
}
//@ expect-buffer: Out = 5 2 3 3 4 8
