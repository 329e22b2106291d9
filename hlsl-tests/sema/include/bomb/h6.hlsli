// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h7.hlsli"
#include "h7.hlsli"
