//@ test: check
// Generated from spec/stages.md: `ObjectRayDirection` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    float3 v = ObjectRayDirection();
//             ^^^^^^^^^^^^^^^^^^ error[E0400]: `ObjectRayDirection` is not available in compute: Entry → ObjectRayDirection
//             = `ObjectRayDirection` is available in: intersection, anyhit, closesthit
}
