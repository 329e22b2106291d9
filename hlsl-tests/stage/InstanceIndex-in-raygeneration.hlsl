//@ test: check
// Generated from spec/stages.md: `InstanceIndex` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    uint v = InstanceIndex();
//           ^^^^^^^^^^^^^ error[E0400]: `InstanceIndex` is not available in raygeneration: Entry → InstanceIndex
//           = `InstanceIndex` is available in: intersection, anyhit, closesthit
}
