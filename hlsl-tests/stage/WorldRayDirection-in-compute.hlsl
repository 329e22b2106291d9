//@ test: check
// Generated from spec/stages.md: `WorldRayDirection` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    float3 v = WorldRayDirection();
//             ^^^^^^^^^^^^^^^^^ error[E0400]: `WorldRayDirection` is not available in compute: Entry → WorldRayDirection
//             = `WorldRayDirection` is available in: intersection, anyhit, closesthit, miss
}
