//@ test: check
// Constructs of newer shader models that dxr-run does not run yet are named with the feature
// and shader model, not reported as unknown names: SM 6.6 descriptor heaps outside the
// initializer of a resource variable, and a sampler taken from the resource heap.
RaytracingAccelerationStructure scene;
RWStructuredBuffer<float> Out;
struct P { float4 c; };

[numthreads(1, 1, 1)]
void CS() {
    Texture2D<float4> t = ResourceDescriptorHeap[3];
    SamplerState s = SamplerDescriptorHeap[0];
    Out[0] = t.SampleLevel(s, float2(0, 0), 0).x;
    Out[1] = ResourceDescriptorHeap[1];
//           ^^^^^^^^^^^^^^^^^^^^^^ error[E0211]: `ResourceDescriptorHeap` is not supported yet
//           = SM 6.6 heaps are read as the initializer of a resource variable (`Texture2D t = ResourceDescriptorHeap[i];`), not yet elsewhere (as a `ConstantBuffer<T>`, in a cast or an expression)
    SamplerState wrong = ResourceDescriptorHeap[2];
//                       ^^^^^^^^^^^^^^^^^^^^^^ error[E0220]: samplers come from `SamplerDescriptorHeap`, not `ResourceDescriptorHeap`
}
