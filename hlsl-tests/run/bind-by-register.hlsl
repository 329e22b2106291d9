//@ test: run
//@ size: 2x1
// Run-file resources can be named by their explicit register instead of their HLSL name:
// `t0, space1`, `register(u1)` (space 0 when not written).
/*@run
[buffers."t0, space1"]
data = [2.5, 4.0]
[buffers."register(u1)"]
count = 2
*/
StructuredBuffer<float> Scales : register(t0, space1);
RWStructuredBuffer<float> Out : register(u1);
RWTexture2D<float4> outTex : register(u0);

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    Out[x] = Scales[x] * 2;
    outTex[DispatchRaysIndex().xy] = float4(Scales[x], 0, 0, 1);
}
//@ expect-buffer: Out = 5 8
