// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h2.hlsli"
#include "h2.hlsli"
