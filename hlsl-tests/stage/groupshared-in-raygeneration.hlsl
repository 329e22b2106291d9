//@ test: check
// Generated from spec/stages.md: `groupshared` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    uint v = gs;
//           ^^ error[E0400]: `groupshared` is not available in raygeneration: Entry → groupshared
//           = `groupshared` is available in: compute
}
