// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h16.hlsli"
#include "h16.hlsli"
