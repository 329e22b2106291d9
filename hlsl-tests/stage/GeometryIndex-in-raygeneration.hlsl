//@ test: check
// Generated from spec/stages.md: `GeometryIndex` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    uint v = GeometryIndex();
//           ^^^^^^^^^^^^^ error[E0400]: `GeometryIndex` is not available in raygeneration: Entry → GeometryIndex
//           = `GeometryIndex` is available in: intersection, anyhit, closesthit
}
