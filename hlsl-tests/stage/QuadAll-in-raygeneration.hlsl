//@ test: check
// Generated from spec/stages.md: `QuadAll` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    bool v = QuadAll(true);
//           ^^^^^^^ error[E0400]: `QuadAll` is not available in raygeneration: Entry → QuadAll
//           = `QuadAll` is available in: compute
}
