//@ test: check
// Generated from spec/stages.md: `ReportHit` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    A ha = (A)0;
    ReportHit(1.0, 0, ha);
//  ^^^^^^^^^ error[E0400]: `ReportHit` is not available in compute: Entry → ReportHit
//  = `ReportHit` is available in: intersection
}
