//@ test: run
//@ size: 2x1
// A glTF scene: its node hierarchy becomes instances with world transforms (a child's
// translation adds to its parent's), InstanceID is the node index, InstanceIndex the order of
// the depth-first walk.
/*@run
[scene]
file = "scenes/two-instances.gltf"
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float4 v; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r = { float3(0.2 + 3 * x, 0.2, 0), 0.0, float3(0, 0, 1), 100.0 };
    P p = { float4(-1, -1, -1, -1) };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = p.v;
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) {
    p.v = float4(RayTCurrent(), InstanceID(), InstanceIndex(), ObjectToWorld3x4()[0][3]);
}

[shader("miss")]
void Miss(inout P p) { p.v = 0; }
//@ expect-pixel: 0 0 = 5 0 0 0
//@ expect-pixel: 1 0 = 7 2 1 3
