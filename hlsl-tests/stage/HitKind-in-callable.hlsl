//@ test: check
// Generated from spec/stages.md: `HitKind` is not available in callable shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("callable")]
void Entry(inout P p) {
    P q = (P)0;
    uint v = HitKind();
//           ^^^^^^^ error[E0400]: `HitKind` is not available in callable: Entry → HitKind
//           = `HitKind` is available in: anyhit, closesthit
}
