// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h4.hlsli"
#include "h4.hlsli"
