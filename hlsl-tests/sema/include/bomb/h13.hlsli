// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h14.hlsli"
#include "h14.hlsli"
