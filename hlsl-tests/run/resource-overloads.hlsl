//@ test: run
//@ dispatch: 1
//@ buffer: Out = 5
// An overload set that mixes functions with resource parameters and plain ones (RTXGI's
// `DDGIGetProbeWorldPosition(coords, volume[, offsets])`), and overloads that differ in the
// kind of their resource (`Texture2D` against `RWTexture2D`) or in their other parameters with
// the same resources (RTXGI's `DDGIStoreProbeRayFrontfaceHit`, with and without a radiance).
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

void Store(RWTexture2D<float4> t, uint2 at, float3 c, float d) { t[at] = float4(c, d); }
void Store(RWTexture2D<float4> t, uint2 at, float d) { t[at].w = d; }

[shader("raygeneration")]
void RG() {
    Out[0] = Position(1);
    Out[1] = Position(1, Offsets);
    Out[2] = Kind(Offsets) * 10 + Kind(Scratch);
    Store(Scratch, uint2(0, 0), float3(1, 2, 3), 4);
    Store(Scratch, uint2(0, 0), 7);
    Out[3] = Scratch[uint2(0, 0)].x;
    Out[4] = Scratch[uint2(0, 0)].w;
}
//@ expect-buffer: Out = 1 6 12 1 7
