//@ test: check
// Generated from spec/stages.md: `ObjectToWorld3x4` is not available in miss shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("miss")]
void Entry(inout P p) {
    P q = (P)0;
    float3x4 v = ObjectToWorld3x4();
//               ^^^^^^^^^^^^^^^^ error[E0400]: `ObjectToWorld3x4` is not available in miss: Entry → ObjectToWorld3x4
//               = `ObjectToWorld3x4` is available in: intersection, anyhit, closesthit
}
