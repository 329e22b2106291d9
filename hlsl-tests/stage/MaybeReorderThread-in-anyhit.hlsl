//@ test: check
// Generated from spec/stages.md: `dx::MaybeReorderThread` is not available in anyhit shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("anyhit")]
void Entry(inout P p, in A a) {
    P q = (P)0;
    dx::MaybeReorderThread(0, 0);
//  ^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `dx::MaybeReorderThread` is not available in anyhit: Entry → dx::MaybeReorderThread
//  = `dx::MaybeReorderThread` is available in: raygeneration
}
