//@ test: check
// Generated from spec/stages.md: `HitKind` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    uint v = HitKind();
//           ^^^^^^^ error[E0400]: `HitKind` is not available in raygeneration: Entry → HitKind
//           = `HitKind` is available in: anyhit, closesthit
}
