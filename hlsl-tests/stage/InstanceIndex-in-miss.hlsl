//@ test: check
// Generated from spec/stages.md: `InstanceIndex` is not available in miss shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("miss")]
void Entry(inout P p) {
    P q = (P)0;
    uint v = InstanceIndex();
//           ^^^^^^^^^^^^^ error[E0400]: `InstanceIndex` is not available in miss: Entry → InstanceIndex
//           = `InstanceIndex` is available in: intersection, anyhit, closesthit
}
