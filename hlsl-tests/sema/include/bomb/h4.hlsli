// Part of sema/include-bomb.hlsl: includes the next header twice, without a guard.
#include "h5.hlsli"
#include "h5.hlsli"
