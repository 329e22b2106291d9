//@ test: run
//@ dispatch: 1
//@ buffer: Out = 8
// SM 6.6 bindless access: `ResourceDescriptorHeap[i]` read as the type of the variable it
// initialises, with constant and run-time indices. The run file fills heap entries by index
// (`[textures."ResourceDescriptorHeap[0]"]`, `[buffers."ResourceDescriptorHeap[2]"]`); the
// heap has as many entries as the highest index named + 1. An entry read as a resource of
// another kind, or an index past the heap, is the null descriptor (reads 0), like an
// unbound resource. One entry read as two element types gets one binding per type (the run
// file's values converted for each). Methods of resources held in variables work as on
// bindings (`Load<T>` of a ByteAddressBuffer). Samplers come from `SamplerDescriptorHeap`.
/*@run
[textures."ResourceDescriptorHeap[0]"]
width = 1
height = 1
data = [0.25, 0.5, 0.75, 1.0]

[textures."ResourceDescriptorHeap[1]"]
width = 2
height = 1
data = [1.0, 0.0, 0.0, 1.0, 3.0, 0.0, 0.0, 1.0]

[buffers."ResourceDescriptorHeap[2]"]
data = [10, 20, 30]

[buffers."ResourceDescriptorHeap[3]"]
data = [7, 9]

[samplers."SamplerDescriptorHeap[0]"]
filter = "linear"
address = "clamp"

[cbuffer]
material = 1
*/
cbuffer Indices { uint material; };
RWStructuredBuffer<float> Out;

[shader("raygeneration")]
void RG() {
    Texture2D<float4> albedo = ResourceDescriptorHeap[0];
    Texture2D<float4> ramp = ResourceDescriptorHeap[NonUniformResourceIndex(material)];
    StructuredBuffer<float> weights = ResourceDescriptorHeap[material + 1];
    SamplerState linearClamp = SamplerDescriptorHeap[0];
    Out[0] = albedo.Load(int3(0, 0, 0)).y;
    Out[1] = ramp.SampleLevel(linearClamp, float2(0.5, 0.5), 0).x;
    Out[2] = weights[2];
    StructuredBuffer<float> wrongKind = ResourceDescriptorHeap[0];
    Out[3] = wrongKind[0];
    Texture2D<float4> pastTheEnd = ResourceDescriptorHeap[7];
    Out[4] = pastTheEnd.Load(int3(0, 0, 0)).x;
    uint w, h;
    ramp.GetDimensions(w, h);
    Out[5] = w * 10 + h;
    StructuredBuffer<uint> asUint = ResourceDescriptorHeap[2];
    Out[6] = asUint[1] + weights[0];
    ByteAddressBuffer raw = ResourceDescriptorHeap[3];
    Out[7] = raw.Load<uint2>(0).y * 10 + raw.Load(0);
}
//@ expect-buffer: Out = 0.5 2 30 0 0 21 30 97
