// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h11.hlsli"
#include "h11.hlsli"
