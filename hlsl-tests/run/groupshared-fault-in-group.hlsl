//@ test: run
//@ dispatch: 1x1x1
// A thread that faults while the rest of its group waits at a barrier stops the group: the
// waiting threads return at once (no hang), and the faulting thread is the one reported (it
// reads a candidate of a query that was never proceeded, which the runtime stops on).
RaytracingAccelerationStructure scene;
RWStructuredBuffer<float> Out;
groupshared float shared_t[4];

[numthreads(4, 1, 1)]
void CS(uint gi : SV_GroupIndex) {
    RayQuery<RAY_FLAG_NONE> q;
    RayDesc r = (RayDesc)0;
    r.TMax = 1;
    q.TraceRayInline(scene, 0, 0xFF, r);
    shared_t[gi] = 0;
    if (gi == 1) {
        shared_t[gi] = q.CandidateTriangleRayT();
    }
    GroupMemoryBarrierWithGroupSync();
    Out[gi] = shared_t[3 - gi];
}
//@ expect-run-error: shader fault at SV_DispatchThreadID (1, 0, 0)
