// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h10.hlsli"
#include "h10.hlsli"
