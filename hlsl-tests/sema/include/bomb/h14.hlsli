// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h15.hlsli"
#include "h15.hlsli"
