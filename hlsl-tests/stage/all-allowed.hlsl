//@ test: check
// Generated from spec/stages.md: every entry stage uses every intrinsic it is allowed. No
// diagnostics.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry_raygeneration() {
    P q = (P)0;
    uint3 v0 = DispatchRaysIndex();
    uint3 v1 = DispatchRaysDimensions();
    RayDesc r2 = (RayDesc)0;
    TraceRay(scene, 0, 0xFF, 0, 1, 0, r2, q);
    CallShader(0, q);
    RayDesc rq4 = (RayDesc)0;
    RayQuery<RAY_FLAG_NONE> query4;
    query4.TraceRayInline(scene, 0, 0xFF, rq4);
    printf("%d", 1);
}

[shader("intersection")]
void Entry_intersection() {
    P q = (P)0;
    uint3 v0 = DispatchRaysIndex();
    uint3 v1 = DispatchRaysDimensions();
    float3 v2 = WorldRayOrigin();
    float3 v3 = WorldRayDirection();
    float v4 = RayTMin();
    float v5 = RayTCurrent();
    uint v6 = RayFlags();
    uint v7 = InstanceIndex();
    uint v8 = InstanceID();
    uint v9 = GeometryIndex();
    uint v10 = PrimitiveIndex();
    float3 v11 = ObjectRayOrigin();
    float3 v12 = ObjectRayDirection();
    float3x4 v13 = ObjectToWorld3x4();
    float4x3 v14 = ObjectToWorld4x3();
    float3x4 v15 = WorldToObject3x4();
    float4x3 v16 = WorldToObject4x3();
    float3x4 v17 = ObjectToWorld();
    float3x4 v18 = WorldToObject();
    A ha19 = (A)0;
    ReportHit(1.0, 0, ha19);
    RayDesc rq20 = (RayDesc)0;
    RayQuery<RAY_FLAG_NONE> query20;
    query20.TraceRayInline(scene, 0, 0xFF, rq20);
    printf("%d", 1);
}

[shader("anyhit")]
void Entry_anyhit(inout P p, in A a) {
    P q = (P)0;
    uint3 v0 = DispatchRaysIndex();
    uint3 v1 = DispatchRaysDimensions();
    float3 v2 = WorldRayOrigin();
    float3 v3 = WorldRayDirection();
    float v4 = RayTMin();
    float v5 = RayTCurrent();
    uint v6 = RayFlags();
    uint v7 = InstanceIndex();
    uint v8 = InstanceID();
    uint v9 = GeometryIndex();
    uint v10 = PrimitiveIndex();
    float3 v11 = ObjectRayOrigin();
    float3 v12 = ObjectRayDirection();
    float3x4 v13 = ObjectToWorld3x4();
    float4x3 v14 = ObjectToWorld4x3();
    float3x4 v15 = WorldToObject3x4();
    float4x3 v16 = WorldToObject4x3();
    float3x4 v17 = ObjectToWorld();
    float3x4 v18 = WorldToObject();
    uint v19 = HitKind();
    IgnoreHit();
    AcceptHitAndEndSearch();
    RayDesc rq22 = (RayDesc)0;
    RayQuery<RAY_FLAG_NONE> query22;
    query22.TraceRayInline(scene, 0, 0xFF, rq22);
    printf("%d", 1);
}

[shader("closesthit")]
void Entry_closesthit(inout P p, in A a) {
    P q = (P)0;
    uint3 v0 = DispatchRaysIndex();
    uint3 v1 = DispatchRaysDimensions();
    float3 v2 = WorldRayOrigin();
    float3 v3 = WorldRayDirection();
    float v4 = RayTMin();
    float v5 = RayTCurrent();
    uint v6 = RayFlags();
    uint v7 = InstanceIndex();
    uint v8 = InstanceID();
    uint v9 = GeometryIndex();
    uint v10 = PrimitiveIndex();
    float3 v11 = ObjectRayOrigin();
    float3 v12 = ObjectRayDirection();
    float3x4 v13 = ObjectToWorld3x4();
    float4x3 v14 = ObjectToWorld4x3();
    float3x4 v15 = WorldToObject3x4();
    float4x3 v16 = WorldToObject4x3();
    float3x4 v17 = ObjectToWorld();
    float3x4 v18 = WorldToObject();
    uint v19 = HitKind();
    RayDesc r20 = (RayDesc)0;
    TraceRay(scene, 0, 0xFF, 0, 1, 0, r20, q);
    CallShader(0, q);
    RayDesc rq22 = (RayDesc)0;
    RayQuery<RAY_FLAG_NONE> query22;
    query22.TraceRayInline(scene, 0, 0xFF, rq22);
    printf("%d", 1);
}

[shader("miss")]
void Entry_miss(inout P p) {
    P q = (P)0;
    uint3 v0 = DispatchRaysIndex();
    uint3 v1 = DispatchRaysDimensions();
    float3 v2 = WorldRayOrigin();
    float3 v3 = WorldRayDirection();
    float v4 = RayTMin();
    float v5 = RayTCurrent();
    uint v6 = RayFlags();
    RayDesc r7 = (RayDesc)0;
    TraceRay(scene, 0, 0xFF, 0, 1, 0, r7, q);
    CallShader(0, q);
    RayDesc rq9 = (RayDesc)0;
    RayQuery<RAY_FLAG_NONE> query9;
    query9.TraceRayInline(scene, 0, 0xFF, rq9);
    printf("%d", 1);
}

[shader("callable")]
void Entry_callable(inout P p) {
    P q = (P)0;
    uint3 v0 = DispatchRaysIndex();
    uint3 v1 = DispatchRaysDimensions();
    CallShader(0, q);
    RayDesc rq3 = (RayDesc)0;
    RayQuery<RAY_FLAG_NONE> query3;
    query3.TraceRayInline(scene, 0, 0xFF, rq3);
    printf("%d", 1);
}

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry_compute() {
    P q = (P)0;
    RayDesc rq0 = (RayDesc)0;
    RayQuery<RAY_FLAG_NONE> query0;
    query0.TraceRayInline(scene, 0, 0xFF, rq0);
    printf("%d", 1);
    uint v2 = gs;
    GroupMemoryBarrier();
    GroupMemoryBarrierWithGroupSync();
    DeviceMemoryBarrier();
    DeviceMemoryBarrierWithGroupSync();
    AllMemoryBarrier();
    AllMemoryBarrierWithGroupSync();
}
