//@ test: check
// Generated from spec/stages.md: `AcceptHitAndEndSearch` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    AcceptHitAndEndSearch();
//  ^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `AcceptHitAndEndSearch` is not available in raygeneration: Entry → AcceptHitAndEndSearch
//  = `AcceptHitAndEndSearch` is available in: anyhit
}
