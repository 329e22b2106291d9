//@ test: run
//@ dispatch: 1
//@ buffer: Out = 10
// HLSL 2021 function templates: template arguments deduced from arguments passed for
// parameters of a bare template-parameter type, or given explicitly (`Twice<float>(2)`); one
// instance per set of types (the IR names them `Twice<float>`), in namespaces too, calling
// other templates. A parameter `T v[3]` given a `float3[3]` makes T `float3` (the element).
RWStructuredBuffer<float> Out;

template<typename T> T Twice(T x) { T y = x; return y + x; }
template<typename T, typename U> T Scale(T v, U s) { return v * (T)s; }
namespace N { template<class U> U Id(U u) { return u; } }
template<typename T> T Pick(bool c, T a, T b) { return c ? a : b; }
template<typename T> T Zero() { return (T)0; }
template<typename T> T Quad(T x) { return Twice(Twice(x)); }
template<typename T> T Interpolate(T v[3], float2 b) {
    return v[0] + b.x * (v[1] - v[0]) + b.y * (v[2] - v[0]);
}

[numthreads(1, 1, 1)]
void CS() {
    Out[0] = Twice(1.5);                        // float: 3
    Out[1] = Twice(3) / 2;                      // int: 6 / 2 = 3 (integer division)
    Out[2] = Twice(float3(1, 2, 3)).z;          // float3: 6
    Out[3] = Twice<float>(2);                   // explicit: 4
    Out[4] = Scale(float2(1, 2), 3).y;          // T = float2, U = int: 6
    Out[5] = N::Id(7.0) + Zero<float>();        // 7
    Out[6] = Pick(false, 1u, 2u);               // 2
    Out[7] = Quad(1.25);                        // 5
    float3 corners[3] = { float3(0, 0, 0), float3(4, 0, 0), float3(0, 8, 0) };
    float3 p = Interpolate(corners, float2(0.25, 0.5));
    Out[8] = p.x;                               // 1
    Out[9] = p.y;                               // 4
}
//@ expect-buffer: Out = 3 3 6 4 6 7 2 5 1 4
