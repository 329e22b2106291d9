//@ test: check
// Generated from spec/stages.md: `QuadAny` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    bool v = QuadAny(true);
//           ^^^^^^^ error[E0400]: `QuadAny` is not available in intersection: Entry → QuadAny
//           = `QuadAny` is available in: compute
}
