//@ test: check
// Generated from spec/stages.md: `QuadAny` is not available in callable shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("callable")]
void Entry(inout P p) {
    P q = (P)0;
    bool v = QuadAny(true);
//           ^^^^^^^ error[E0400]: `QuadAny` is not available in callable: Entry → QuadAny
//           = `QuadAny` is available in: compute
}
