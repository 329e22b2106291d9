//@ test: check
// Errors on the layered texture kinds: cube maps have no Load, read-only textures cannot be
// written, texel offsets are not supported on them yet; a longer coordinate is truncated.
TextureCube<float4> Sky;
Texture3D<float> Volume;
Texture2DArray<float4> Layers;
SamplerState S;
RWStructuredBuffer<float4> Out;

[numthreads(1, 1, 1)]
void CS() {
    Out[0] = Sky.Load(int3(0, 0, 0));
//               ^^^^ error[E0223]: `TextureCube<float4>` has no method `Load`
    Volume[uint3(0, 0, 0)] = 1;
//  ^^^^^^^^^^^^^^^^^^^^^^ error[E0206]: cannot write to `Volume`: a `Texture3D<float>` is read-only
    Out[1] = Layers.SampleLevel(S, float3(0, 0, 0), 0, int2(1, 0));
//                                                     ^^^^^^^^^^ error[E0211]: texel offsets on `Texture2DArray` are not supported yet
    Out[2] = Layers.SampleLevel(S, float4(0, 0, 0, 0), 0);
//                                 ^^^^^^^^^^^^^^^^^^ warning[W0001]: implicit truncation of vector type
}
