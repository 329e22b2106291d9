//@ test: run
//@ dispatch: 3x1x1
// A run-time fault in a compute shader names the thread by SV_DispatchThreadID: thread 1 reads
// a candidate of a query that was never proceeded (fact sheet §8 leaves it undefined, so the
// runtime stops). The lowest failing thread is reported, whatever the scheduling.
RaytracingAccelerationStructure scene;
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    RayQuery<RAY_FLAG_NONE> q;
    RayDesc r = (RayDesc)0;
    r.TMax = 1;
    q.TraceRayInline(scene, 0, 0xFF, r);
    if (id.x >= 1) {
        Out[id.x] = q.CandidateTriangleRayT();
    }
}
//@ expect-run-error: shader fault at SV_DispatchThreadID (1, 0, 0)
