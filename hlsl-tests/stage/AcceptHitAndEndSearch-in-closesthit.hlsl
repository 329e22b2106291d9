//@ test: check
// Generated from spec/stages.md: `AcceptHitAndEndSearch` is not available in closesthit shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("closesthit")]
void Entry(inout P p, in A a) {
    P q = (P)0;
    AcceptHitAndEndSearch();
//  ^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `AcceptHitAndEndSearch` is not available in closesthit: Entry → AcceptHitAndEndSearch
//  = `AcceptHitAndEndSearch` is available in: anyhit
}
