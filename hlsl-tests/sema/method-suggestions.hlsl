//@ test: check
// Unknown resource methods are suggested from the method table of their resource class.
Texture2D<float4> T;
SamplerState S;
RWByteAddressBuffer Raw;
RWStructuredBuffer<float> Out;

[shader("raygeneration")]
void RG() {
    float4 g = T.Gathr(S, float2(0, 0));
//               ^^^^^ error[E0223]: `Texture2D<float4>` has no method `Gathr`
//               = help: did you mean `Gather`?
    float4 l = T.SampleLvl(S, float2(0, 0), 0);
//               ^^^^^^^^^ error[E0223]: `Texture2D<float4>` has no method `SampleLvl`
//               = help: did you mean `SampleLevel`?
    Raw.InterlockedAd(0, 1);
//      ^^^^^^^^^^^^^ error[E0223]: `RWByteAddressBuffer` has no method `InterlockedAd`
//      = help: did you mean `InterlockedAdd`?
    uint n = Out.IncrementCountr();
//               ^^^^^^^^^^^^^^^ error[E0223]: `RWStructuredBuffer<float>` has no method `IncrementCountr`
//               = help: did you mean `IncrementCounter`?
    Out[0] = g.x + l.x + n;
}
