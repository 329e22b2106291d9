//@ test: check
// Generated from spec/stages.md: `ObjectToWorld` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    float3x4 v = ObjectToWorld();
//               ^^^^^^^^^^^^^ error[E0400]: `ObjectToWorld` is not available in compute: Entry → ObjectToWorld
//               = `ObjectToWorld` is available in: intersection, anyhit, closesthit
}
