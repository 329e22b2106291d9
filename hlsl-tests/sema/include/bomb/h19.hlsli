// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h20.hlsli"
#include "h20.hlsli"
