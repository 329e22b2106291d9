//@ test: check
// Trees written on Windows spell includes with `\` and in any case; DXC there accepts them. On
// Linux the file is still found, with a warning naming the spelling on disk.
#include "INCLUDE\Common.hlsli"
//^^^^^^^^ warning[W0006]: `INCLUDE\Common.hlsli` was found as `include/common.hlsli`: the spelling differs in case or separators
//  = DXC on Windows accepts it; on a case-sensitive file system only this fallback finds it

[shader("miss")]
void Miss(inout Payload p) { p.color = p.color * 0.5 + RED; }
