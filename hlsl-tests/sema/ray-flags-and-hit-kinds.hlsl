//@ test: check
// Constant ray-flag combinations DXR calls invalid, and constant hit kinds outside 0..127.
RaytracingAccelerationStructure scene;
struct P { float4 c; };
struct A { float x; };
[shader("raygeneration")]
void RG() {
    RayDesc r = (RayDesc)0;
    P p = (P)0;
    TraceRay(scene, RAY_FLAG_CULL_BACK_FACING_TRIANGLES | RAY_FLAG_CULL_FRONT_FACING_TRIANGLES, 0xFF, 0, 1, 0, r, p);
//                  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0401]: invalid ray flags 0x030: CULL_BACK_FACING_TRIANGLES and CULL_FRONT_FACING_TRIANGLES exclude each other
    TraceRay(scene, RAY_FLAG_FORCE_OPAQUE | RAY_FLAG_CULL_OPAQUE, 0xFF, 0, 1, 0, r, p);
//                  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0401]: invalid ray flags 0x041: at most one of FORCE_OPAQUE, FORCE_NON_OPAQUE, CULL_OPAQUE and CULL_NON_OPAQUE may be set
}
[shader("intersection")]
void IS() {
    A a = (A)0;
    ReportHit(1.0, 200, a);
//                 ^^^ error[E0402]: hit kind 200 is outside 0..127
}
