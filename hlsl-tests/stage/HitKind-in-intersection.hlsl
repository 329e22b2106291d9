//@ test: check
// Generated from spec/stages.md: `HitKind` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    uint v = HitKind();
//           ^^^^^^^ error[E0400]: `HitKind` is not available in intersection: Entry → HitKind
//           = `HitKind` is available in: anyhit, closesthit
//           = DXC accepts HitKind() in intersection shaders, but its value there is undefined
}
