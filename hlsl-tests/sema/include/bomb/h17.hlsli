// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h18.hlsli"
#include "h18.hlsli"
