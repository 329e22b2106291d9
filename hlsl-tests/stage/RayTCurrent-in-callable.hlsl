//@ test: check
// Generated from spec/stages.md: `RayTCurrent` is not available in callable shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("callable")]
void Entry(inout P p) {
    P q = (P)0;
    float v = RayTCurrent();
//            ^^^^^^^^^^^ error[E0400]: `RayTCurrent` is not available in callable: Entry → RayTCurrent
//            = `RayTCurrent` is available in: intersection, anyhit, closesthit, miss
}
