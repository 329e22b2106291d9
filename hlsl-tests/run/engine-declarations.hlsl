//@ test: run
//@ dispatch: 1
//@ buffer: Out = 4
// Declarations engine trees share between stages: interpolation modifiers (meaningless
// without pixel shaders, and contextual: `linear` stays a usable name), DXC's `RAY_FLAG`
// enum type, and bounded resource arrays past 4096 elements.
struct Interpolants {
    nointerpolation uint id : ID;
    centroid float2 uv : UV;
    linear float a;
    noperspective float b;
    sample float c;
};

float Ramp(float linear) { return 2 * linear; }

RWStructuredBuffer<float> Out;
Texture2D<float4> Bindless[5000];

[shader("raygeneration")]
void RG() {
    RAY_FLAG flags = RAY_FLAG_CULL_BACK_FACING_TRIANGLES | RAY_FLAG_FORCE_OPAQUE;
    Interpolants v = (Interpolants)0;
    v.a = 1.5;
    Out[0] = flags;
    Out[1] = Ramp(v.a);
    uint w, h;
    Bindless[4999].GetDimensions(w, h);
    // An unbound slot reads as a null descriptor: no texels.
    Out[2] = w + h;
    Out[3] = Bindless[4999].Load(int3(0, 0, 0)).w;
}
//@ expect-buffer: Out = 17 3 0 0
