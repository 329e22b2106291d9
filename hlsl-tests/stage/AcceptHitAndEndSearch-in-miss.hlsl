//@ test: check
// Generated from spec/stages.md: `AcceptHitAndEndSearch` is not available in miss shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("miss")]
void Entry(inout P p) {
    P q = (P)0;
    AcceptHitAndEndSearch();
//  ^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `AcceptHitAndEndSearch` is not available in miss: Entry → AcceptHitAndEndSearch
//  = `AcceptHitAndEndSearch` is available in: anyhit
}
