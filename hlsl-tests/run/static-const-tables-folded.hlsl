//@ test: run
//@ dispatch: 1
//@ buffer: Out = 16
// `static const` tables whose initializers are constants are computed by sema into the
// library's constant data (a 65536-entry table compiles in 0.2 s instead of 47 s as one store
// per value): floats, negative and converted integers, bools, a matrix, a struct with mixed
// fields, a double narrowed toward zero, and beside them a table that needs a math call (still
// computed by the constant initializer). Read with an index known only at run time.
RWStructuredBuffer<float> Out;
struct Entry { int id; bool on; float2 w; };
static const float F[4] = { 0.5, -1.25, 3, 1e-3 };
static const int I[3] = { -7, 2147483647, 3.9 };
static const bool B[2] = { true, false };
static const float3x3 M = { 1, 2, 3, 4, 5, 6, 7, 8, 9 };
static const Entry E[2] = { { 5, true, float2(0.25, 0.75) }, { -1, false, float2(2, 4) } };
static const double D[1] = { 1.0000000001 };
static const float S[2] = { sin(0.5), 2 };

[numthreads(1, 1, 1)]
void main() {
    uint z = (uint)Out[15];
    Out[0] = F[z + 1];
    Out[1] = F[z + 3] * 1000;
    Out[2] = I[z];
    Out[3] = I[z + 2];
    Out[4] = B[z] ? 1 : 0;
    Out[5] = B[z + 1] ? 1 : 0;
    Out[6] = M[z + 1][z + 2];
    Out[7] = E[z].id + E[z].w.y;
    Out[8] = E[z + 1].on ? 1 : E[z + 1].w.x;
    Out[9] = (float)D[z] == 1.0 ? 1 : 0;
    Out[10] = S[z] + S[z + 1];
    Out[11] = I[z + 1] == 2147483647 ? 1 : 0;
}
//@ expect-buffer: Out = -1.25 1 -7 3 1 0 6 5.75 2 1 2.4794255 1 0 0 0 0
