// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h21.hlsli"
#include "h21.hlsli"
