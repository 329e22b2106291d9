//@ test: check
// Resource arrays: a constant index past the end, unbounded arrays and using the array whole
// are errors (run-time indices are fine: run/resource-arrays.hlsl).
Texture2D<float4> Layers[4];
StructuredBuffer<float> Bindless[] : register(t0, space1);
//                      ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0211]: unbounded resource arrays are not supported yet: `Bindless`
//                      = give the array a size (one binding per element); uses of this array are not reported again
RWStructuredBuffer<float4> Out;

float4 First(Texture2D<float4> t) { return t.Load(int3(0, 0, 0)); }

[numthreads(4, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    Out[0] = Layers[id.x].Load(int3(0, 0, 0));
    Out[1] = Layers[4].Load(int3(0, 0, 0));
//                  ^ error[E0231]: index 4 is outside `Layers` (4 elements)
    Out[2] = Bindless[id.x][0];
    Out[3] = First(Layers);
//                 ^^^^^^ error[E0211]: the resource array `Layers` is used whole; pass or use one element (`Layers[0]`)
}
