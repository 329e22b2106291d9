//@ test: check
// Generated from spec/stages.md: `GeometryIndex` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    uint v = GeometryIndex();
//           ^^^^^^^^^^^^^ error[E0400]: `GeometryIndex` is not available in compute: Entry → GeometryIndex
//           = `GeometryIndex` is available in: intersection, anyhit, closesthit
}
