//@ test: run
//@ size: 6x1
// Any-hit shaders and flags (fact sheet §5): two quads at z = 1 (instance 0) and z = 2
// (instance 1, InstanceID 7). Each pixel traces one ray along +z with other flags:
// 0: the any-hit shader ignores instance 0, so the far quad is hit;
// 1: RAY_FLAG_FORCE_OPAQUE: no any-hit runs, the near quad is hit;
// 2: AcceptHitAndEndSearch on the first candidate ends the search;
// 3: RAY_FLAG_CULL_BACK_FACING_TRIANGLES with the quads seen from the back: miss;
// 4: instance mask 0x02 only: the near quad (mask 0x01) is skipped;
// 5: ACCEPT_FIRST_HIT_AND_END_SEARCH with RAY_FLAG_FORCE_OPAQUE: the first (near) quad.
/*@run
[pipeline]
max_recursion_depth = 1
[[scene.blas]]
name = "quad"
[[scene.blas.geometry]]
# clockwise seen from -z: front faces towards the camera
positions = [[-1.0, -1.0, 0.0], [-1.0, 1.0, 0.0], [1.0, 1.0, 0.0], [1.0, -1.0, 0.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.instance]]
blas = "quad"
translate = [0.0, 0.0, 1.0]
mask = 1
[[scene.instance]]
blas = "quad"
translate = [0.0, 0.0, 2.0]
id = 7
mask = 2
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float t; float id; float anyhits; float kind; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r = { float3(0.2, 0.3, 0), 0.0, float3(0, 0, 1), 100.0 };
    uint flags = RAY_FLAG_NONE;
    uint mask = 0xFF;
    if (x == 1) flags = RAY_FLAG_FORCE_OPAQUE;
    if (x == 3) { r.Origin.z = 5; r.Direction = float3(0, 0, -1); flags = RAY_FLAG_CULL_BACK_FACING_TRIANGLES; }
    if (x == 4) mask = 0x02;
    if (x == 5) flags = RAY_FLAG_FORCE_OPAQUE | RAY_FLAG_ACCEPT_FIRST_HIT_AND_END_SEARCH;
    P p = { -1, -1, 0, -1 };
    TraceRay(scene, flags, mask, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = float4(p.t, p.id, p.anyhits, p.kind);
}

[shader("anyhit")]
void AH(inout P p, BuiltInTriangleIntersectionAttributes a) {
    p.anyhits += 1;
    if (DispatchRaysIndex().x == 2) {
        AcceptHitAndEndSearch();
    }
    if (InstanceIndex() == 0) {
        IgnoreHit();
    }
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) {
    p.t = RayTCurrent();
    p.id = InstanceID();
    p.kind = HitKind();
}

[shader("miss")]
void Miss(inout P p) { p.t = 0; }
//@ expect-pixel: 0 0 = 2 7 2 254
//@ expect-pixel: 1 0 = 1 0 0 254
//@ expect-pixel: 2 0 = 1 0 1 254
//@ expect-pixel: 3 0 = 0 -1 0 -1
//@ expect-pixel: 4 0 = 2 7 1 254
//@ expect-pixel: 5 0 = 1 0 0 254
