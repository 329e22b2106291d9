//@ test: check
// Generated from spec/stages.md: `HitKind` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    uint v = HitKind();
//           ^^^^^^^ error[E0400]: `HitKind` is not available in compute: Entry → HitKind
//           = `HitKind` is available in: anyhit, closesthit
}
