//@ test: check
// Generated from spec/stages.md: `ObjectRayOrigin` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    float3 v = ObjectRayOrigin();
//             ^^^^^^^^^^^^^^^ error[E0400]: `ObjectRayOrigin` is not available in compute: Entry → ObjectRayOrigin
//             = `ObjectRayOrigin` is available in: intersection, anyhit, closesthit
}
