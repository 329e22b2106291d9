//@ test: check
// Generated from spec/stages.md: `groupshared` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    uint v = gs;
//           ^^ error[E0400]: `groupshared` is not available in intersection: Entry → groupshared
//           = `groupshared` is available in: compute
}
