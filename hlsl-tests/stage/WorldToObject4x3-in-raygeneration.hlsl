//@ test: check
// Generated from spec/stages.md: `WorldToObject4x3` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    float4x3 v = WorldToObject4x3();
//               ^^^^^^^^^^^^^^^^ error[E0400]: `WorldToObject4x3` is not available in raygeneration: Entry → WorldToObject4x3
//               = `WorldToObject4x3` is available in: intersection, anyhit, closesthit
}
