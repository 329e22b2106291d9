// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h3.hlsli"
#include "h3.hlsli"
