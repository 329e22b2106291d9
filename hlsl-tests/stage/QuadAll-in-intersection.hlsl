//@ test: check
// Generated from spec/stages.md: `QuadAll` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    bool v = QuadAll(true);
//           ^^^^^^^ error[E0400]: `QuadAll` is not available in intersection: Entry → QuadAll
//           = `QuadAll` is available in: compute
}
