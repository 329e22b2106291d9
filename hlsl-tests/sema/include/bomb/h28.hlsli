// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h29.hlsli"
#include "h29.hlsli"
