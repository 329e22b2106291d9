//@ test: check
// Generated from spec/stages.md: `QuadAny` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    bool v = QuadAny(true);
//           ^^^^^^^ error[E0400]: `QuadAny` is not available in raygeneration: Entry → QuadAny
//           = `QuadAny` is available in: compute
}
