//@ test: check
// Generated from spec/stages.md: `RayFlags` is not available in callable shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("callable")]
void Entry(inout P p) {
    P q = (P)0;
    uint v = RayFlags();
//           ^^^^^^^^ error[E0400]: `RayFlags` is not available in callable: Entry → RayFlags
//           = `RayFlags` is available in: intersection, anyhit, closesthit, miss
}
