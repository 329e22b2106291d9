//@ test: run
//@ dispatch: 2x1x1
// A compute entry ([numthreads]) run as `dxr-run render --dispatch 2x1x1`: two groups of 2×2
// threads make a 4×2 thread grid. SV_DispatchThreadID = group × numthreads + group thread,
// SV_GroupIndex = y·2 + x within the group. Out has no run-file size, so it gets one element per
// thread (8). Group-thread IDs may be declared narrower than uint3 (uint2 here).
RWStructuredBuffer<uint4> Out;
RWStructuredBuffer<uint> Index;

[numthreads(2, 2, 1)]
void CS(uint3 dtid : SV_DispatchThreadID, uint gid : SV_GroupID, uint2 gtid : SV_GroupThreadID,
        uint gi : SV_GroupIndex) {
    uint i = dtid.y * 4 + dtid.x;
    Out[i] = uint4(dtid.x, dtid.y, gid, gtid.x * 10 + gtid.y);
    Index[i] = gi;
}
//@ expect-buffer: Out = 0 0 0 0   1 0 0 10   2 0 1 0   3 0 1 10
//@ expect-buffer: Out = 0 1 0 1   1 1 0 11   2 1 1 1   3 1 1 11
//@ expect-buffer: Index = 0 1 0 1  2 3 2 3
