//@ test: run
//@ dispatch: 1
//@ buffer: Out = 10
//@ buffer: Written = 1
//@ buffer: Records = 1
// Matrices in buffer memory are stored column by column, as DXC does (a bare
// `StructuredBuffer<float2x3>` always; a struct field unless it is `row_major`), while run-file
// values and dumps stay row by row. `Flat` holds the same element as raw memory: column by
// column (1 4 2 5 3 6) for M, row by row for Rec.rm.
/*@run
[buffers.M]
data = [1, 2, 3, 4, 5, 6]
[buffers.Flat]
data = [1, 4, 2, 5, 3, 6]
[buffers.Recs]
data = [1, 2, 3, 4, 5, 6,  7, 8, 9, 10, 11, 12,  99]
*/
struct Rec { float2x3 cm; row_major float2x3 rm; float tag; };
StructuredBuffer<float2x3> M;
StructuredBuffer<float> Flat;
StructuredBuffer<Rec> Recs;
RWStructuredBuffer<float2x3> Written;
RWStructuredBuffer<Rec> Records;
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    float2x3 m = M[0];
    uint same = 0;
    for (uint i = 0; i < 2; i++)
        for (uint j = 0; j < 3; j++)
            same += m[i][j] == Flat[j * 2 + i] ? 1 : 0;
    Out[0] = same;                         // 6: element (i, j) sits at column j, row i
    Out[1] = M[0][1][2];                   // 6: a row of the stored matrix, then a lane
    uint r = id.x + 1;
    Out[2] = M[0][r].y + M[0]._m01;        // 5 + 2
    Out[3] = mul(M[0], float3(1, 1, 1)).y; // 15
    Rec rec = Recs[0];                     // a struct copy converts the column-major field
    Out[4] = rec.cm[1][0] * 10 + rec.rm[1][0];   // 40 + 10
    Out[5] = Recs[0].rm[0][2] + Recs[0].tag;     // 9 + 99
    Written[0] = m;                        // stored column by column again
    Written[0][1][1] = 50;                 // one element of the stored matrix
    rec.tag = 1;
    Records[0] = rec;
    Records[0].cm[0] = float3(-1, -2, -3);
    Out[6] = Written[0][1][1];             // 50
    Out[7] = Written[0][0][2];             // 3
    Out[8] = Records[0].cm[0][2];          // -3
    Out[9] = Records[0].rm[1][2];          // 12
}
//@ expect-buffer: Out = 6 6 7 15 50 108 50 3 -3 12
//@ expect-buffer: Written = 1 2 3 4 50 6
//@ expect-buffer: Records = -1 -2 -3 4 5 6  7 8 9 10 11 12  1
