// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h8.hlsli"
#include "h8.hlsli"
