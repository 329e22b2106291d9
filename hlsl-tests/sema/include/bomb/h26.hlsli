// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h27.hlsli"
#include "h27.hlsli"
