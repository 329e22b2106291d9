//@ test: run
//@ dispatch: 1
//@ buffer: Out = 6
// `#pragma pack_matrix` sets the default packing of the constant-buffer matrices declared after
// it (a `row_major`/`column_major` modifier still wins): A (column_major, the default) takes
// three registers, so afterA sits at 40; B (row_major by the pragma) two, so afterB sits at 28;
// C is column_major by its modifier. Values set by name land right in either packing
// (cli.rs `reflect_json` checks the offsets).
/*@run
[cbuffer]
A = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]
afterA = 7.0
B = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]
afterB = 8.0
C = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]
*/
cbuffer Before { float2x3 A; float afterA; };
#pragma pack_matrix(row_major)
cbuffer After { float2x3 B; float afterB; column_major float2x3 C; };
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS() {
    Out[0] = A[1][2];                              // 6
    Out[1] = B[1][2];                              // 6
    Out[2] = C[0][1];                              // 2
    Out[3] = afterA * 10 + afterB;                 // 78
    Out[4] = mul(B, float3(1, 1, 1)).y;            // 15
    Out[5] = mul(float2(1, 1), A).z;               // 9
}
//@ expect-buffer: Out = 6 6 2 78 15 9
