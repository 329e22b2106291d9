//@ test: check
// Generated from spec/stages.md: `WorldRayOrigin` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    float3 v = WorldRayOrigin();
//             ^^^^^^^^^^^^^^ error[E0400]: `WorldRayOrigin` is not available in raygeneration: Entry → WorldRayOrigin
//             = `WorldRayOrigin` is available in: intersection, anyhit, closesthit, miss
}
