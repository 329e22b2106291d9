//@ test: check
// Warnings that cost performance or precision: a payload field no shader reads, a TraceRay
// whose payload is never read, implicit float-to-int narrowing, implicit vector truncation.
// They do not fail a check without -WX.
RaytracingAccelerationStructure scene;
RWTexture2D<float4> outTex;
struct Payload {
    float3 color;
    float unusedDistance;
//        ^^^^^^^^^^^^^^ warning[W0003]: payload field `Payload.unusedDistance` is never read
};

[shader("raygeneration")]
void RG() {
    RayDesc r = { float3(0, 0, 0), 0, float3(0, 0, 1), 10 };
    Payload p;
    p.color = 0;
    TraceRay(scene, 0, 0xFF, 0, 1, 0, r, p);
    int level = p.color.x * 4;
//              ^^^^^^^^^^^^^ warning[W0002]: implicit conversion from `float` to `int` may lose data
    float2 rg = p.color;
//              ^^^^^^^ warning[W0001]: implicit truncation of vector type
    outTex[DispatchRaysIndex().xy] = float4(rg, level, 1);
    // One warning, although both the division and the assignment meet the truncation.
    float2 lerpValues = (float2)DispatchRaysIndex() / DispatchRaysDimensions();
//                      ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ warning[W0001]: implicit truncation of vector type
    outTex[uint2(1, 0)] = float4(lerpValues, 0, 1);
    // The result of this trace goes nowhere.
    Payload lost;
    lost.color = 0;
    TraceRay(scene, 0, 0xFF, 0, 1, 0, r, lost);
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ warning[W0004]: the payload `lost` of this TraceRay is never read
}

[shader("closesthit")]
void CH(inout Payload p, BuiltInTriangleIntersectionAttributes a) {
    p.color = float3(a.barycentrics, 1);
    p.unusedDistance = RayTCurrent();
}
