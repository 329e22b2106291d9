//@ test: check
// Resource arrays: a constant index past the end of a sized array, two dimensions and using the
// array whole are errors (run-time indices are fine: run/resource-arrays.hlsl; an unbounded
// array takes any index: run/unbounded-resource-arrays.hlsl).
Texture2D<float4> Layers[4];
StructuredBuffer<float> Bindless[] : register(t0, space1);
Texture2D<float> Grid[2][2];
//               ^^^^^^^^^^ error[E0211]: multi-dimensional resource arrays are not supported yet: `Grid`
//               = use one dimension (one binding per element); uses of this array are not reported again
RWStructuredBuffer<float4> Out;

float4 First(Texture2D<float4> t) { return t.Load(int3(0, 0, 0)); }

[numthreads(4, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    Out[0] = Layers[id.x].Load(int3(0, 0, 0));
    Out[1] = Layers[4].Load(int3(0, 0, 0));
//                  ^ error[E0231]: index 4 is outside `Layers` (4 elements)
    Out[2] = Bindless[id.x][0] + Bindless[9][0];
    Out[3] = First(Layers);
//                 ^^^^^^ error[E0211]: the resource array `Layers` is used whole; pass or use one element (`Layers[0]`)
}
