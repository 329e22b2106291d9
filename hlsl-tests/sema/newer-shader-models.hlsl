//@ test: check
// Constructs of newer shader models that dxr-run does not run yet are named with the feature
// and shader model, not reported as unknown names: SM 6.6 descriptor heaps and DXR 1.2 (SM 6.9)
// shader execution reordering.
RaytracingAccelerationStructure scene;
RWStructuredBuffer<float> Out;
struct P { float4 c; };

[numthreads(1, 1, 1)]
void CS() {
    Texture2D<float4> t = ResourceDescriptorHeap[3];
//                        ^^^^^^^^^^^^^^^^^^^^^^ error[E0211]: `ResourceDescriptorHeap` is not supported yet
//                        = `ResourceDescriptorHeap` and `SamplerDescriptorHeap` are shader model 6.6; declare the resources instead (an unbounded array `Texture2D t[] : register(t0, space1)` for bindless access)
    SamplerState s = SamplerDescriptorHeap[0];
//                   ^^^^^^^^^^^^^^^^^^^^^ error[E0211]: `SamplerDescriptorHeap` is not supported yet
    Out[0] = 1;
}

[shader("raygeneration")]
void RG() {
    dx::HitObject h;
//  ^^^^^^^^^^^^^ error[E0211]: `dx::HitObject` is not supported yet
//  = `dx::HitObject` and `dx::MaybeReorderThread` are DXR 1.2 (shader model 6.9); dxr-run runs DXR 1.0 and 1.1 (up to lib_6_8)
    dx::MaybeReorderThread(0);
//  ^^^^^^^^^^^^^^^^^^^^^^ error[E0211]: `dx::MaybeReorderThread` is not supported yet
}
