//@ test: check
// Generated from spec/stages.md: `groupshared` is not available in miss shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("miss")]
void Entry(inout P p) {
    P q = (P)0;
    uint v = gs;
//           ^^ error[E0400]: `groupshared` is not available in miss: Entry → groupshared
//           = `groupshared` is available in: compute
}
