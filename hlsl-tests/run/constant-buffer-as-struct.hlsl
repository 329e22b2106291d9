//@ test: run
//@ dispatch: 1
//@ buffer: Out = 3
// A `ConstantBuffer<T>` used as a whole, as engines do: passed to a function that takes a `T`,
// copied into a `T` local, assigned to one. Each copy converts from constant-buffer packing
// (the array's elements start 16-byte registers, the nested struct a new one).
/*@run
[cbuffer]
"View.origin" = [1.0, 2.0, 3.0]
"View.scale" = 10.0
"View.weights[0]" = 0.5
"View.weights[1]" = 0.25
"View.light.dir" = [0.0, 1.0, 0.0]
"View.light.power" = 4.0
*/
struct Light { float3 dir; float power; };
struct ViewConstants {
    float3 origin;
    float scale;
    float weights[2];
    Light light;
};
ConstantBuffer<ViewConstants> View : register(b0);
RWStructuredBuffer<float4> Out;

float4 Summary(ViewConstants v) {
    return float4(v.origin * v.scale, v.weights[0] + v.weights[1]);
}

[shader("raygeneration")]
void RG() {
    Out[0] = Summary(View);
    ViewConstants copy = View;
    Out[1] = float4(copy.light.dir * copy.light.power, copy.weights[1]);
    ViewConstants later = (ViewConstants)0;
    later = View;
    Out[2] = float4(later.origin, later.light.power);
}
//@ expect-buffer: Out = 10 20 30 0.75  0 4 0 0.25  1 2 3 4
