//@ test: check
// #include (twice, kept once by #pragma once), object- and function-like macros with # and ##,
// #if with defined() and arithmetic, and a diagnostic inside a macro expansion, which points
// at the macro's use and names the macro.
#include "common.hlsli"
#include "include/common.hlsli"

#define SQR(x) ((x) * (x))
#define FIELD(a, b) a ## b
#define SCALE 2

#if defined(COMMON_INCLUDED) && SCALE * 2 == 4
[shader("miss")]
void Miss(inout Payload p) {
    p.color = RED * SQR(SCALE);
    float FIELD(my, Value) = 1;
    p.color.x += myValue;
}
#else
#error the condition above must hold
#endif

#define BAD(v) v.colour
float3 f(Payload p) { return BAD(p); }
//                           ^^^^^^ error[E0223]: `Payload` has no field `colour`
//                           = in expansion of macro `BAD`
//                           = help: did you mean `color`?

#pragma something_unknown
//^^^^^^^ warning[W0010]: `#pragma something_unknown` is ignored
