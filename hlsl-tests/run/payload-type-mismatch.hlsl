//@ test: run
//@ size: 1x1
// Every TraceRay passes `Payload`, but the miss shader bound by the (default) pipeline takes
// `Other`: building the pipeline fails before any ray is traced, naming both types.
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct Payload { float4 c; };
struct Other { float4 c; float extra; };

[shader("raygeneration")]
void RG() {
    RayDesc r = { float3(0, 0, -3), 0.0, float3(0, 0, -1), 100.0 };
    Payload p = { float4(0, 0, 0, 0) };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = p.c;
}

[shader("miss")]
void Miss(inout Other o) { o.c = 1; o.extra = 2; }
//@ expect-run-error: miss shader `Miss` takes payload `Other` (20 bytes), but every TraceRay in the library passes `Payload` (16 bytes)
