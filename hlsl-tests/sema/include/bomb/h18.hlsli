// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h19.hlsli"
#include "h19.hlsli"
