//@ test: check
// Generated from spec/stages.md: `AcceptHitAndEndSearch` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    AcceptHitAndEndSearch();
//  ^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `AcceptHitAndEndSearch` is not available in intersection: Entry → AcceptHitAndEndSearch
//  = `AcceptHitAndEndSearch` is available in: anyhit
}
