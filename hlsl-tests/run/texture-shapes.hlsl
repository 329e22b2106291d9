//@ test: run
//@ dispatch: 1
//@ buffer: Out = 23
// Texture1D, Texture1DArray, Texture2DArray, Texture3D, TextureCube and TextureCubeArray from
// inline run-file data (`layers`: array slices, 3D slices, cube faces +X −X +Y −Y +Z −Z, cube
// after cube; inline values of int textures are stored as ints): Load, indexing, SampleLevel with
// point and linear filtering, GetDimensions. Array slices are round(w); 3D textures filter
// between slices; a cube direction picks its face by the major axis.
/*@run
[textures.Line]
width = 4
height = 1
data = [0.0, 1.0, 2.0, 3.0]
[textures.Layers]
width = 2
height = 1
layers = 3
data = [0.0, 1.0, 10.0, 11.0, 20.0, 21.0]
[textures.Volume]
width = 2
height = 1
layers = 2
data = [0.0, 1.0, 10.0, 11.0]
[textures.Sky]
width = 1
height = 1
layers = 6
data = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
[textures.Lines]
width = 2
height = 1
layers = 2
data = [0.0, 1.0, 10.0, 11.0]
[textures.Skies]
width = 1
height = 1
layers = 12
data = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 11.0, 12.0, 13.0, 14.0, 15.0, 16.0]
[textures.Ids]
width = 2
height = 1
layers = 1
data = [7.0, -3.0]
[samplers.Nearest]
filter = "point"
address = "clamp"
[samplers.Smooth]
filter = "linear"
address = "clamp"
*/
Texture1D<float> Line;
Texture2DArray<float> Layers;
Texture3D<float> Volume;
TextureCube<float> Sky;
Texture1DArray<float> Lines;
TextureCubeArray<float> Skies;
Texture2DArray<int> Ids;
SamplerState Nearest;
SamplerState Smooth;
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS() {
    uint w, h, e;
    Out[0] = Line.Load(int2(2, 0));                                        // 2
    Out[1] = Line[3];                                                      // 3
    Out[2] = Line.SampleLevel(Nearest, 0.6, 0);                            // texel 2
    Line.GetDimensions(w);
    Out[3] = w;                                                            // 4
    Out[4] = Layers.Load(int4(1, 0, 2, 0));                                // 21
    Out[5] = Layers[uint3(0, 0, 1)];                                       // 10
    Out[6] = Layers.SampleLevel(Nearest, float3(0.75, 0.5, 1.4), 0);       // slice 1, texel 1: 11
    Layers.GetDimensions(w, h, e);
    Out[7] = w * 100 + h * 10 + e;                                         // 213
    Out[8] = Volume.SampleLevel(Smooth, float3(0.25, 0.5, 0.5), 0);        // halfway between slices: 5
    Out[9] = Volume.Load(int4(1, 0, 1, 0));                                // 11
    Out[10] = Sky.SampleLevel(Nearest, float3(1, 0.2, -0.3), 0);           // +X: 1
    Out[11] = Sky.SampleLevel(Nearest, float3(-1, 0, 0), 0);               // -X: 2
    Out[12] = Sky.SampleLevel(Nearest, float3(0.1, 2, 0), 0);              // +Y: 3
    Out[13] = Sky.SampleLevel(Nearest, float3(0, -1, 0.5), 0);             // -Y: 4
    Out[14] = Sky.SampleLevel(Nearest, float3(0, 0, 1), 0) * 10 + Sky.SampleLevel(Nearest, float3(0.3, 0, -1), 0);  // +Z, -Z: 56
    Sky.GetDimensions(w, h);
    Out[15] = w + h;                                                       // 2
    Out[16] = Lines.Load(int3(1, 1, 0));                                   // 11
    Out[17] = Lines[uint2(0, 1)];                                          // 10
    Out[18] = Lines.SampleLevel(Nearest, float2(0.7, 0.9), 0);             // slice 1, texel 1: 11
    Lines.GetDimensions(w, e);
    Out[19] = w * 10 + e;                                                  // 22
    Out[20] = Skies.SampleLevel(Nearest, float4(0, -1, 0, 1), 0);          // cube 1, -Y: 14
    Skies.GetDimensions(w, h, e);
    Out[21] = w * 100 + h * 10 + e;                                        // 112
    Out[22] = Ids.Load(int4(0, 0, 0, 0)) * 10 + Ids[uint3(1, 0, 0)];      // int texels: 67
}
//@ expect-buffer: Out = 2 3 2 4  21 10 11 213  5 11 1 2  3 4 56 2  11 10 11 22  14 112 67
