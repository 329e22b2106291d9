// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h28.hlsli"
#include "h28.hlsli"
