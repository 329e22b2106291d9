// The second file: hit and miss shaders using the first file's payload type. Macros do not
// cross files (each is preprocessed on its own), so HIT_MARK is undefined here.
#ifdef HIT_MARK
#error HIT_MARK leaked from the other file
#endif

[shader("closesthit")]
void CH(inout Payload p, BuiltInTriangleIntersectionAttributes a) { p.c = float4(RayTCurrent(), 1, 0, 1); }

[shader("miss")]
void Miss(inout Payload p) { p.c = float4(0, 0, 1, 1); }
