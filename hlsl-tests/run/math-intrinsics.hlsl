//@ test: run
//@ size: 8x1
// Math intrinsics with DXC's definitions (fact sheet §9.6): pow through exp2/log2 with a
// constant exponent of 2 as x*x, fmod with the dividend's sign, min/max/saturate ignoring NaN,
// integer sign, bit counting, half conversions, and the vector functions.
RWTexture2D<float4> outTex;

[shader("raygeneration")]
void RG() {
    uint2 px = DispatchRaysIndex().xy;
    float zero = px.y;
    float nan = zero / zero;
    float4 r = 0;
    if (px.x == 0) r = float4(pow(2, 10), pow(-2, 2.0), exp(zero), log2(8));
    else if (px.x == 1) r = float4(fmod(-7.5, 2), frac(-0.25), sign(-3.5), step(1, 0.5));
    else if (px.x == 2) r = float4(min(nan, 2), max(1, nan), saturate(nan), clamp(5, 0, 3));
    else if (px.x == 3) r = float4(countbits(0xF0u), reversebits(1u) == 0x80000000u, firstbithigh(-1) == 0xFFFFFFFFu, firstbitlow(8u));
    else if (px.x == 4) r = float4(asfloat(0x3f800000u), f16tof32(f32tof16(1.5)), smoothstep(0, 1, 0.5), length(float3(3, 4, 0)));
    else if (px.x == 5) r = float4(dot(float3(1, 2, 3), float3(4, 5, 6)), cross(float3(1, 0, 0), float3(0, 1, 0)).z, reflect(float3(1, -1, 0), float3(0, 1, 0)).y, distance(float2(0, 0), float2(3, 4)));
    else if (px.x == 6) r = float4(sin(zero), cos(zero), atan2(1, 1) * 4, degrees(3.14159265));
    else r = float4(any(float3(0, 0, 1)), all(float3(1, 1, 0)), select(bool2(true, false), float2(1, 2), float2(3, 4)).y, isnan(nan));
    outTex[px] = r;
}
//@ expect-pixel: 0 0 = 1024 4 1 3
//@ expect-pixel: 1 0 = -1.5 0.75 -1 0
//@ expect-pixel: 2 0 = 2 1 0 3
//@ expect-pixel: 3 0 = 4 1 1 3
//@ expect-pixel: 4 0 = 1 1.5 0.5 5
//@ expect-pixel: 5 0 = 32 1 1 5
//@ expect-pixel: 6 0 = 0 1 3.1415927 180 ~1e-4
//@ expect-pixel: 7 0 = 1 0 4 1
