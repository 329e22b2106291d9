//@ test: run
//@ dispatch: 1
//@ buffer: Out = 4
// Resource parameters on member functions (an instance per resource argument, with `this`,
// called from outside and from a sibling method) and default arguments after a resource
// parameter.
/*@run
[textures.Albedo]
width = 1
height = 1
data = [0.5, 0.25, 0.0, 1.0]
[textures.Mask]
width = 1
height = 1
data = [2.0, 0.0, 0.0, 1.0]
*/
Texture2D<float4> Albedo;
Texture2D<float4> Mask;
RWStructuredBuffer<float> Out;

float Fetch(Texture2D<float4> t, int channel = 0, float scale = 1) {
    return t.Load(int3(0, 0, 0))[channel] * scale;
}

struct Layer {
    float weight;
    float Read(Texture2D<float4> t) { return t.Load(int3(0, 0, 0)).x * weight; }
    float Both(Texture2D<float4> a, Texture2D<float4> b) { return Read(a) + Read(b); }
};

[shader("raygeneration")]
void RG() {
    Layer l;
    l.weight = 10;
    Out[0] = Fetch(Albedo) + Fetch(Albedo, 1) * 100;
    Out[1] = Fetch(Mask, 0, 3);
    Out[2] = l.Read(Albedo) + l.Read(Mask);
    Out[3] = l.Both(Albedo, Mask);
}
//@ expect-buffer: Out = 25.5 6 25 25
