// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h13.hlsli"
#include "h13.hlsli"
