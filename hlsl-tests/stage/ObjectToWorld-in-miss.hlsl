//@ test: check
// Generated from spec/stages.md: `ObjectToWorld` is not available in miss shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("miss")]
void Entry(inout P p) {
    P q = (P)0;
    float3x4 v = ObjectToWorld();
//               ^^^^^^^^^^^^^ error[E0400]: `ObjectToWorld` is not available in miss: Entry → ObjectToWorld
//               = `ObjectToWorld` is available in: intersection, anyhit, closesthit
}
