//@ test: run
//@ dispatch: 2
//@ buffer: Out = 4
// An acceleration structure held in a local, returned by a function (bindless engines look
// theirs up: `RaytracingAccelerationStructure tlas = GetTLAS(i);`), for TraceRay and RayQuery.
/*@run
[[scene.blas]]
name = "quad"
[[scene.blas.geometry]]
opaque = true
positions = [[-1.0, -1.0, 5.0], [-1.0, 1.0, 5.0], [1.0, 1.0, 5.0], [1.0, -1.0, 5.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.instance]]
blas = "quad"
*/
RaytracingAccelerationStructure Scenes[1];
RWStructuredBuffer<float> Out;
struct Payload { float t; };

RaytracingAccelerationStructure GetScene(uint i) { return Scenes[i]; }

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r = { float3(x * 3.0 - 0.5, 0.25, 0), 0.0, float3(0, 0, 1), 100.0 };
    RaytracingAccelerationStructure tlas = GetScene(0);
    Payload p = { -1 };
    TraceRay(tlas, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    Out[x] = p.t;
    RayQuery<RAY_FLAG_NONE> q;
    q.TraceRayInline(GetScene(0), 0, 0xFF, r);
    while (q.Proceed()) {}
    Out[2 + x] = q.CommittedStatus();
}

[shader("closesthit")]
void Hit(inout Payload p, BuiltInTriangleIntersectionAttributes a) { p.t = RayTCurrent(); }

[shader("miss")]
void Miss(inout Payload p) { p.t = 0; }
//@ expect-buffer: Out = 5 0 1 0
