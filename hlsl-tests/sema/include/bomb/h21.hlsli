// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h22.hlsli"
#include "h22.hlsli"
