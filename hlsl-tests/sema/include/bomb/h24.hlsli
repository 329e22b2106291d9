// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h25.hlsli"
#include "h25.hlsli"
