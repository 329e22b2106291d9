// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h17.hlsli"
#include "h17.hlsli"
