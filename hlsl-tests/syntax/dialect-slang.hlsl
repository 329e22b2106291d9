//@ test: check
// A Slang file (`__import`, generics, modules) is named as Slang, with what to do, instead of a
// cascade of syntax errors.
__import scene_types;
//^^^^^^^^ error[E0003]: `__import` is not HLSL that DXC compiles to DXIL
//= Slang, not HLSL: compile it to HLSL first (`slangc -target hlsl`)
__generic<T> T Twice(T v) { return v + v; }
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS() {
    Out[0] = Twice(1.0);
}
