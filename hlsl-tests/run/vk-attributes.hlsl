//@ test: run
//@ dispatch: 1
//@ buffer: Out = 2
// `[[vk::…]]` attributes (SPIR-V only) are accepted wherever engines put them: on globals,
// struct members, parameters and constant buffers; they mean nothing to DXR.
/*@run
[cbuffer]
scale = 2
*/
struct [[vk::location(0)]] Tagged { [[vk::location(1)]] float v; };
[[vk::binding(0, 1)]] RWStructuredBuffer<float> Out;
[[vk::binding(1, 0)]] cbuffer Params { [[vk::offset(0)]] float scale; };

float Scaled([[vk::location(2)]] float x) { return x * scale; }

[shader("raygeneration")]
void RG() {
    Tagged t = { 3 };
    Out[0] = Scaled(t.v);
    Out[1] = scale;
}
//@ expect-buffer: Out = 6 2
