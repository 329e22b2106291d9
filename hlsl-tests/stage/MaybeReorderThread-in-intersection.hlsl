//@ test: check
// Generated from spec/stages.md: `dx::MaybeReorderThread` is not available in intersection shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("intersection")]
void Entry() {
    P q = (P)0;
    dx::MaybeReorderThread(0, 0);
//  ^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `dx::MaybeReorderThread` is not available in intersection: Entry → dx::MaybeReorderThread
//  = `dx::MaybeReorderThread` is available in: raygeneration
}
