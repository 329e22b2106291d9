//@ test: check
// Generated from spec/stages.md: `WorldToObject` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    float3x4 v = WorldToObject();
//               ^^^^^^^^^^^^^ error[E0400]: `WorldToObject` is not available in raygeneration: Entry → WorldToObject
//               = `WorldToObject` is available in: intersection, anyhit, closesthit
}
