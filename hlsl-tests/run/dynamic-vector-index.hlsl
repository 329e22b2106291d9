//@ test: run
//@ dispatch: 1
//@ buffer: Out = 8
// Run-time vector component indexing (`v[axis]`), for reads and writes, on locals held in
// registers and on vectors in memory (struct fields, matrix rows), on call results, bool and
// integer vectors, with `++` and `*=`; past the last component a read gives 0 and a write is
// dropped ([policy], as for arrays). A constant index past the end is E0231.
RWStructuredBuffer<float> Out;
struct S { float3 v; };
float3 Make() { return float3(7, 8, 9); }

[numthreads(1, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    float3 a = float3(1, 2, 3);
    int axis = (int)id.x + 1;
    Out[0] = a[axis];            // 2
    a[axis + 1] = 10;            // a.z = 10
    a[axis + 5] = 99;            // dropped
    Out[1] = a.z + a[axis + 6];  // 10 + 0
    float s = 0;
    for (int i = 0; i < 3; i++) s += a[i];
    Out[2] = s;                  // 1 + 2 + 10
    S st;
    st.v = a;
    st.v[axis] *= 3;
    Out[3] = st.v.y;             // 6
    Out[4] = Make()[axis];       // 8
    float3x3 m = float3x3(1, 2, 3, 4, 5, 6, 7, 8, 9);
    Out[5] = m[axis][axis + 1];  // m[1][2] = 6
    bool4 b = bool4(false, false, false, false);
    b[axis] = true;
    Out[6] = b.y ? 1 : 0;        // 1
    uint2 u = uint2(3, 4);
    u[axis - 1]++;
    Out[7] = u.x;                // 4
}
//@ expect-buffer: Out = 2 10 13 6 8 6 1 4
