//@ test: check
// Generated from spec/stages.md: `GeometryIndex` is not available in miss shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("miss")]
void Entry(inout P p) {
    P q = (P)0;
    uint v = GeometryIndex();
//           ^^^^^^^^^^^^^ error[E0400]: `GeometryIndex` is not available in miss: Entry → GeometryIndex
//           = `GeometryIndex` is available in: intersection, anyhit, closesthit
}
