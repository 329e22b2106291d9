//@ test: check
// Generated from spec/stages.md: `WorldToObject` is not available in callable shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("callable")]
void Entry(inout P p) {
    P q = (P)0;
    float3x4 v = WorldToObject();
//               ^^^^^^^^^^^^^ error[E0400]: `WorldToObject` is not available in callable: Entry → WorldToObject
//               = `WorldToObject` is available in: intersection, anyhit, closesthit
}
