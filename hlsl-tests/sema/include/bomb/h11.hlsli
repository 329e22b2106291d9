// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h12.hlsli"
#include "h12.hlsli"
