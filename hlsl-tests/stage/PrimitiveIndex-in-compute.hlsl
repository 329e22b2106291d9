//@ test: check
// Generated from spec/stages.md: `PrimitiveIndex` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    uint v = PrimitiveIndex();
//           ^^^^^^^^^^^^^^ error[E0400]: `PrimitiveIndex` is not available in compute: Entry → PrimitiveIndex
//           = `PrimitiveIndex` is available in: intersection, anyhit, closesthit
}
