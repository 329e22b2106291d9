//@ test: check
// Generated from spec/stages.md: `ObjectRayOrigin` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    float3 v = ObjectRayOrigin();
//             ^^^^^^^^^^^^^^^ error[E0400]: `ObjectRayOrigin` is not available in raygeneration: Entry → ObjectRayOrigin
//             = `ObjectRayOrigin` is available in: intersection, anyhit, closesthit
}
