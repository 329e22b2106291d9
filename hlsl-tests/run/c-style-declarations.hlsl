//@ test: run
//@ dispatch: 1
//@ buffer: Out = 6
// C-style declarations real shaders carry: `typedef struct { … } Name;` (anonymous or named),
// a struct defined with its variables (`struct Light { … } gLight;`, here a `$Globals`
// uniform), structs nested in structs (`Outer::Inner`, named unqualified inside), `?:` choosing
// between structs (only the chosen operand runs), and the predefined `__LINE__`,
// `__HLSL_VERSION` and `__SHADER_TARGET_MAJOR`.
/*@run
[cbuffer]
"gLight.intensity" = 2.5
*/
RWStructuredBuffer<float> Out;
typedef struct { float a; float b; } Pair;
typedef struct Span_ { float lo; float hi; } Span;
struct Light { float intensity; } gLight;
struct Outer {
    struct Inner { float v; } inner;
    Inner spare;
    float w;
};
static int calls = 0;
Pair Make(float x) { calls += 1; Pair p; p.a = x; p.b = 2 * x; return p; }

[numthreads(1, 1, 1)]
void CS() {
    Pair p = Make(1);
    Span s; s.lo = 3; s.hi = 4;
    Outer o; o.inner.v = 5; o.spare.v = 6; o.w = 7;
    Outer::Inner direct; direct.v = 8;
    Pair q = p.a > 0 ? p : Make(9);              // Make(9) does not run
    Out[0] = q.b + s.hi;                         // 2 + 4
    Out[1] = o.inner.v + o.spare.v + direct.v;   // 19
    Out[2] = calls;                              // 1
    Out[3] = gLight.intensity;                   // 2.5
    Out[4] = __LINE__;                           // 36
#if __HLSL_VERSION >= 2021 && __SHADER_TARGET_MAJOR >= 6
    Out[5] = 1;
#else
    Out[5] = 0;
#endif
}
//@ expect-buffer: Out = 6 19 1 2.5 36 1
