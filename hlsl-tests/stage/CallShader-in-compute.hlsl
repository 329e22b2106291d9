//@ test: check
// Generated from spec/stages.md: `CallShader` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    CallShader(0, q);
//  ^^^^^^^^^^ error[E0400]: `CallShader` is not available in compute: Entry → CallShader
//  = `CallShader` is available in: raygeneration, closesthit, miss, callable
}
