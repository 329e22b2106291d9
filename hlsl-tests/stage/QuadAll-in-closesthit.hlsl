//@ test: check
// Generated from spec/stages.md: `QuadAll` is not available in closesthit shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("closesthit")]
void Entry(inout P p, in A a) {
    P q = (P)0;
    bool v = QuadAll(true);
//           ^^^^^^^ error[E0400]: `QuadAll` is not available in closesthit: Entry → QuadAll
//           = `QuadAll` is available in: compute
}
