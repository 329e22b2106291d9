//@ test: check
// Generated from spec/stages.md: `InstanceID` is not available in miss shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("miss")]
void Entry(inout P p) {
    P q = (P)0;
    uint v = InstanceID();
//           ^^^^^^^^^^ error[E0400]: `InstanceID` is not available in miss: Entry → InstanceID
//           = `InstanceID` is available in: intersection, anyhit, closesthit
}
