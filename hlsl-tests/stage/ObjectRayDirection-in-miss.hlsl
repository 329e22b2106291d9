//@ test: check
// Generated from spec/stages.md: `ObjectRayDirection` is not available in miss shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("miss")]
void Entry(inout P p) {
    P q = (P)0;
    float3 v = ObjectRayDirection();
//             ^^^^^^^^^^^^^^^^^^ error[E0400]: `ObjectRayDirection` is not available in miss: Entry → ObjectRayDirection
//             = `ObjectRayDirection` is available in: intersection, anyhit, closesthit
}
