//@ test: run
//@ dispatch: 1
//@ buffer: Out = 3
// An overload set that mixes functions with resource parameters and plain ones (RTXGI's
// `DDGIGetProbeWorldPosition(coords, volume[, offsets])`), and overloads that differ in the
// kind of their resource (`Texture2D` against `RWTexture2D`).
/*@run
[textures.Offsets]
width = 1
height = 1
data = [5, 0, 0, 0]
*/
Texture2D<float4> Offsets;
RWTexture2D<float4> Scratch;
RWStructuredBuffer<float> Out;

float Position(float base) { return base; }
float Position(float base, Texture2D<float4> offsets) { return base + offsets.Load(int3(0, 0, 0)).x; }

float Kind(Texture2D<float4> t) { return 1; }
float Kind(RWTexture2D<float4> t) { return 2; }

[shader("raygeneration")]
void RG() {
    Out[0] = Position(1);
    Out[1] = Position(1, Offsets);
    Out[2] = Kind(Offsets) * 10 + Kind(Scratch);
}
//@ expect-buffer: Out = 1 6 12
