// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h24.hlsli"
#include "h24.hlsli"
