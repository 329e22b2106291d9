//@ test: check
// Generated from spec/stages.md: `CallShader` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    CallShader(0, q);
//  ^^^^^^^^^^ error[E0400]: `CallShader` is not available in intersection: Entry → CallShader
//  = `CallShader` is available in: raygeneration, closesthit, miss, callable
}
