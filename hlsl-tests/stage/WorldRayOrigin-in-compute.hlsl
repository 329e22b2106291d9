//@ test: check
// Generated from spec/stages.md: `WorldRayOrigin` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    float3 v = WorldRayOrigin();
//             ^^^^^^^^^^^^^^ error[E0400]: `WorldRayOrigin` is not available in compute: Entry → WorldRayOrigin
//             = `WorldRayOrigin` is available in: intersection, anyhit, closesthit, miss
}
