//@ test: check
// `#include MACRO` (C's computed include): the macro expands to "file" (or <file>), as engine
// trees write `#include SHADER_COMMON_HEADER`.
#define HEADER_DIR(name) name
#define COMMON_HEADER HEADER_DIR("include/common.hlsli")
#include COMMON_HEADER
#if COMMON_INCLUDED != 1
#error the computed include was not read
#endif
#define NOT_A_PATH 42
#include NOT_A_PATH
//^^^^^^^^ error[E0014]: `#include` expects "file" or <file>

[shader("miss")]
void Miss(inout Payload p) { p.color = p.color * 0.5 + RED; }
