//@ test: check
// Generated from spec/stages.md: `ReportHit` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    A ha = (A)0;
    ReportHit(1.0, 0, ha);
//  ^^^^^^^^^ error[E0400]: `ReportHit` is not available in raygeneration: Entry → ReportHit
//  = `ReportHit` is available in: intersection
}
