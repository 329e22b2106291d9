//@ test: run
//@ dispatch: 1x1x1
//@ buffer: Out = 2
// A function template over the query's flags (`template<uint F> … RayQuery<F> q`) deduces F
// from the argument, one instance per flag set, and shares the query (reference semantics).
RaytracingAccelerationStructure scene;
RWStructuredBuffer<uint2> Out;

template<uint F>
uint2 Trace(RayQuery<F> q) {
    RayDesc r;
    r.Origin = float3(0, 0, -1);
    r.Direction = float3(0, 0, 1);
    r.TMin = 0;
    r.TMax = 10;
    q.TraceRayInline(scene, RAY_FLAG_NONE, 0xFF, r);
    q.Proceed();
    return uint2(F, q.CommittedStatus());
}

[numthreads(1, 1, 1)]
void CS() {
    RayQuery<RAY_FLAG_FORCE_OPAQUE> a;
    RayQuery<RAY_FLAG_CULL_BACK_FACING_TRIANGLES | RAY_FLAG_SKIP_PROCEDURAL_PRIMITIVES> b;
    Out[0] = Trace(a);
    Out[1] = Trace(b) + uint2(0, a.CommittedStatus() == COMMITTED_NOTHING ? 100 : 0);
}
//@ expect-buffer: Out = 1 0  528 100
