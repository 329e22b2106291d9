//@ test: check
// The slide declares its output as `RWTexture`, which HLSL does not have.
RWTexture<float4> outTex;
//^^^^^^^^^ error[E0201]: unknown type `RWTexture`
//= help: did you mean `RWTexture2D`?

[shader("raygeneration")]
void RG() {
    // Uses of the badly typed global report nothing more.
    outTex[DispatchRaysIndex().xy] = float4(1, 0, 0, 1);
}
