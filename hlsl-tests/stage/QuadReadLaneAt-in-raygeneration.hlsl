//@ test: check
// Generated from spec/stages.md: `QuadReadLaneAt` is not available in raygeneration shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("raygeneration")]
void Entry() {
    P q = (P)0;
    uint v = QuadReadLaneAt(1u, 0u);
//           ^^^^^^^^^^^^^^ error[E0400]: `QuadReadLaneAt` is not available in raygeneration: Entry → QuadReadLaneAt
//           = `QuadReadLaneAt` is available in: compute
}
