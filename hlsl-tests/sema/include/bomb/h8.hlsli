// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h9.hlsli"
#include "h9.hlsli"
