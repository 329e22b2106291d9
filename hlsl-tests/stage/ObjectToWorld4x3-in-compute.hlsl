//@ test: check
// Generated from spec/stages.md: `ObjectToWorld4x3` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    float4x3 v = ObjectToWorld4x3();
//               ^^^^^^^^^^^^^^^^ error[E0400]: `ObjectToWorld4x3` is not available in compute: Entry → ObjectToWorld4x3
//               = `ObjectToWorld4x3` is available in: intersection, anyhit, closesthit
}
