//@ test: check
// Generated from spec/stages.md: `ObjectRayDirection` is not available in callable shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("callable")]
void Entry(inout P p) {
    P q = (P)0;
    float3 v = ObjectRayDirection();
//             ^^^^^^^^^^^^^^^^^^ error[E0400]: `ObjectRayDirection` is not available in callable: Entry → ObjectRayDirection
//             = `ObjectRayDirection` is available in: intersection, anyhit, closesthit
}
