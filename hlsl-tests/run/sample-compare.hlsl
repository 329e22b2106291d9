//@ test: run
//@ dispatch: 1
//@ buffer: Out = 3
// Comparison sampling, as shadow maps use it: each texel the filter reads passes (1) when
// `reference <= depth` (the sampler's `less_equal`) and the results are filtered, so a linear
// comparison sampler gives percentage-closer filtering; GatherCmp returns the four results in
// Gather's order; SampleCmpLevel (SM 6.7) samples the one level there is.
/*@run
[textures.Depth]
width = 2
height = 2
data = [0.2, 0.4, 0.6, 0.8]

[samplers.Pcf]
filter = "linear"
address = "clamp"
comparison = "less_equal"

[samplers.Nearest]
filter = "point"
address = "clamp"
comparison = "less_equal"
*/
Texture2D<float> Depth;
SamplerComparisonState Pcf;
SamplerComparisonState Nearest;
RWStructuredBuffer<float4> Out;

[shader("raygeneration")]
void RG() {
    float2 centre = float2(0.5, 0.5);
    Out[0] = float4(
        Depth.SampleCmpLevelZero(Nearest, float2(0.25, 0.25), 0.3),
        Depth.SampleCmpLevelZero(Nearest, float2(0.25, 0.25), 0.1),
        Depth.SampleCmpLevelZero(Pcf, centre, 0.5),
        Depth.SampleCmpLevelZero(Pcf, centre, 0.3));
    Out[1] = Depth.GatherCmpRed(Pcf, centre, 0.5);
    Out[2] = float4(Depth.SampleCmpLevel(Pcf, centre, 0.3, 2.0), Depth.GatherCmp(Nearest, centre, 0.7).xyz);
}
//@ expect-buffer: Out = 0 1 0.5 0.75  1 1 0 0  0.75 0 1 0
