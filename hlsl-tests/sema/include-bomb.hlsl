//@ test: check
// Headers that each include the next one twice, 30 deep, without guards, would include 2^30
// files; past 4096 includes in one translation unit it is an E0014 and the output is dropped.
#include "bomb/h0.hlsli"
//^^^^^^^^ error[E0014]: more than 4096 `#include`s in one translation unit
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS() { Out[0] = 1; }
