// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h26.hlsli"
#include "h26.hlsli"
