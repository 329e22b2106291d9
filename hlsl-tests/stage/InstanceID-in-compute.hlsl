//@ test: check
// Generated from spec/stages.md: `InstanceID` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    uint v = InstanceID();
//           ^^^^^^^^^^ error[E0400]: `InstanceID` is not available in compute: Entry → InstanceID
//           = `InstanceID` is available in: intersection, anyhit, closesthit
}
