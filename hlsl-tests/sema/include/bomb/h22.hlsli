// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h23.hlsli"
#include "h23.hlsli"
