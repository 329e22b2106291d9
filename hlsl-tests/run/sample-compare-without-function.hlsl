//@ test: run
//@ dispatch: 1
// A comparison sample through a sampler that has no comparison function (the run file leaves
// out `comparison`) stops with an error that says what to set, instead of comparing with
// nothing.
/*@run
[textures.Depth]
width = 1
height = 1
data = [0.5]
*/
Texture2D<float> Depth;
SamplerComparisonState Shadow;
RWStructuredBuffer<float> Out;

[shader("raygeneration")]
void RG() {
    Out[0] = Depth.SampleCmpLevelZero(Shadow, float2(0.5, 0.5), 0.25);
}
//@ expect-run-error: `SampleCmpLevelZero` with a sampler that has no comparison function
