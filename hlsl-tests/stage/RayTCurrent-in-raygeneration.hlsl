//@ test: check
// Generated from spec/stages.md: `RayTCurrent` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    float v = RayTCurrent();
//            ^^^^^^^^^^^ error[E0400]: `RayTCurrent` is not available in raygeneration: Entry → RayTCurrent
//            = `RayTCurrent` is available in: intersection, anyhit, closesthit, miss
}
