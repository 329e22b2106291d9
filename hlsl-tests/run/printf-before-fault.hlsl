//@ test: run
//@ dispatch: 1x1x1
// What a shader printed before it faulted is kept with the error (the CLI prints it before the
// error message): the value that led to the fault is in the log.
RaytracingAccelerationStructure scene;
RWStructuredBuffer<float> Out;

[shader("raygeneration")]
void RG() {
    RayQuery<RAY_FLAG_NONE> q;
    RayDesc r = (RayDesc)0;
    r.TMax = 1;
    q.TraceRayInline(scene, 0, 0xFF, r);
    bool found = q.Proceed();
    printf("Proceed() returned %d", found);
    Out[0] = q.CandidateTriangleRayT();
}
//@ expect-run-error: shader fault at DispatchRaysIndex (0, 0, 0)
//@ expect-print: [0, 0, 0] RG: Proceed() returned 0
