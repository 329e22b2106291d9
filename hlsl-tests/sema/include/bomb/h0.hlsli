// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h1.hlsli"
#include "h1.hlsli"
