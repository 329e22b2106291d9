//@ test: ir
// `#pragma pack_matrix` inside a cbuffer, struct or function body (engines switch packing
// around one member): the members after it take the packing, and it stays in force after the
// body, to the end of the file, as DXC reads it.
cbuffer Around {
    float a;            // 0
#pragma pack_matrix(row_major)
    float3x2 m;         // 16: row_major, 3 rows of float2, 40 bytes
#pragma pack_matrix(column_major)
    float b;            // 56
    float3x2 n;         // 64: column_major, 2 columns of float3, 28 bytes
};

void SetsRowMajor() {
#pragma pack_matrix(row_major)
}

cbuffer After {
    float3x2 k;         // 0: row_major from the function's pragma, 40 bytes
    float c;            // 40
};
RWTexture2D<float> outTex;

[shader("raygeneration")]
void RG() {
    SetsRowMajor();
    outTex[DispatchRaysIndex().xy] = a + m._m21 + b + n._m21 + k._m21 + c;
}
