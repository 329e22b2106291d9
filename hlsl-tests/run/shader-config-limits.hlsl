//@ test: run
//@ size: 1x1
// The run file's shader config (D3D12_RAYTRACING_SHADER_CONFIG) bounds payload sizes: this
// 20-byte payload exceeds a 16-byte MaxPayloadSizeInBytes, so the pipeline is refused.
/*@run
[pipeline]
max_payload_size = 16
max_attribute_size = 8
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float4 c; float t; };

[shader("raygeneration")]
void RG() {
    RayDesc r = { float3(0, 0, -3), 0.0, float3(0, 0, 1), 100.0 };
    P p = { float4(0, 0, 0, 0), 0 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = float4(p.c.xyz, p.t);
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.c = 1; p.t = RayTCurrent(); }
//@ expect-run-error: closesthit shader `CH` uses payload `P` of 20 bytes, above max_payload_size 16
