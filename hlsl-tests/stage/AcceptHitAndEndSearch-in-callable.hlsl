//@ test: check
// Generated from spec/stages.md: `AcceptHitAndEndSearch` is not available in callable shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("callable")]
void Entry(inout P p) {
    P q = (P)0;
    AcceptHitAndEndSearch();
//  ^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `AcceptHitAndEndSearch` is not available in callable: Entry → AcceptHitAndEndSearch
//  = `AcceptHitAndEndSearch` is available in: anyhit
}
