//@ test: run
//@ size: 2x1
// Integer and conversion rules that differ from Rust and Cranelift defaults (fact sheet §9.3–9.4):
// division truncates toward zero, the remainder takes the dividend's sign, shift counts are masked,
// division by zero gives all ones instead of trapping, float→int saturates and maps NaN to 0.
RWTexture2D<int4> outTex;

[shader("raygeneration")]
void RG() {
    uint2 p = DispatchRaysIndex().xy;
    int zero = (int)p.y;              // 0, but not a constant
    uint uzero = p.y;
    if (p.x == 0) {
        outTex[p] = int4(-7 / 2, -7 % 2, 1 << (33 + zero), (int)(7u / uzero));
    } else {
        float big = 3e9f + zero;
        float nan = (0.0f * zero) / (0.0f * zero);
        outTex[p] = int4((int)big, (int)(-big), (int)nan, (int)-1.5f);
    }
}
//@ expect-pixel: 0 0 = -3 -1 2 -1
//@ expect-pixel: 1 0 = 2147483647 -2147483648 0 -1 ~1
