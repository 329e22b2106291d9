// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h6.hlsli"
#include "h6.hlsli"
