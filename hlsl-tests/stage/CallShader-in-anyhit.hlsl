//@ test: check
// Generated from spec/stages.md: `CallShader` is not available in anyhit shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("anyhit")]
void Entry(inout P p, in A a) {
    P q = (P)0;
    CallShader(0, q);
//  ^^^^^^^^^^ error[E0400]: `CallShader` is not available in anyhit: Entry → CallShader
//  = `CallShader` is available in: raygeneration, closesthit, miss, callable
}
