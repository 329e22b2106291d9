//@ test: check
// A multisampled texture is read by sample: `Load(int2, int sample)` and `GetDimensions`; it
// has no sampling methods, and its Load takes the sample index.
Texture2DMS<float4> Msaa;
SamplerState S;
RWStructuredBuffer<float4> Out;

[numthreads(1, 1, 1)]
void CS() {
    Out[0] = Msaa.SampleLevel(S, float2(0, 0), 0);
//                ^^^^^^^^^^^ error[E0223]: `Texture2DMS<float4>` has no method `SampleLevel`
    Out[1] = Msaa.Load(int2(0, 0));
//           ^^^^^^^^^^^^^^^^^^^^^ error[E0234]: `Load` takes 2 arguments, found 1
    Out[2] = Msaa.Load(int2(0, 0), 0);
}
