//@ test: ir
// Constant-buffer packing (fact sheet §9.7): 16-byte rows, no member straddles a row, a matrix
// starts a new row with one register per column (column_major, the default) or per row.
cbuffer Packed {
    float a;            // 0
    float3 b;           // 4
    float2x3 d;         // 16: 3 columns, 40 bytes
    row_major float2x3 e; // 64: 2 rows, 28 bytes
    float2 g;           // 96: at 92 it would straddle a row
    float3 h;           // 112: at 104 it would straddle
};
RWTexture2D<float> outTex;

[shader("raygeneration")]
void RG() {
    outTex[DispatchRaysIndex().xy] = a + b.x + d._m12 + e._m12 + g.y + h.z;
}
