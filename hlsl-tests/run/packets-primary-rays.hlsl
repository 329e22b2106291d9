//@ test: run
//@ dispatch: 8x4x1
//@ buffer: First = 32
//@ buffer: Any = 32
//@ buffer: Back = 32
//@ buffer: T = 32
//@ expect-packet-rays: 58
// Ray-generation threads trace in packets (DispatchOptions::packets, spec/pipeline.md,
// "Traversal paths"): the 4×2-pixel blocks of an 8×4 launch trace parallel rays at a quad of
// two triangles (0 above the diagonal y = x, 1 below) from x = -1.05 + 0.3·i, y = -0.9 + 0.6·j.
// Each thread traces three rays:
// - a nearest-hit ray along +z: walked with its block's (columns 0 and 7 miss the quad's box
//   and are not walked; thread (3, 1) returns before tracing, so its block walks 5);
// - the same ray with ACCEPT_FIRST_HIT_AND_END_SEARCH: walked together too, each ray's first
//   hit in its own walk's order;
// - for even columns only, a ray from behind along -z: the lanes that diverged (odd columns
//   have returned) meet again, and the even ones are walked together.
// 23 + 23 + 12 = 58 rays in packets; the harness also runs the case with packets off and
// through the interpreter, and both must agree bit for bit.
/*@run
[pipeline]
hit_groups = [{ closest_hit = "CH" }]
miss = ["Miss"]
[[scene.blas]]
name = "quad"
[[scene.blas.geometry]]
positions = [[-1.0, -1.0, 5.0], [-1.0, 1.0, 5.0], [1.0, 1.0, 5.0], [1.0, -1.0, 5.0]]
indices = [[0, 1, 2], [0, 2, 3]]
[[scene.instance]]
blas = "quad"
*/
RaytracingAccelerationStructure scene;
RWStructuredBuffer<uint> First;
RWStructuredBuffer<uint> Any;
RWStructuredBuffer<uint> Back;
RWStructuredBuffer<uint> T;
struct P { uint prim; float t; };

[shader("raygeneration")]
void RG() {
    uint2 px = DispatchRaysIndex().xy;
    uint i = px.y * 8 + px.x;
    if (px.x == 3 && px.y == 1) {
        First[i] = 55;
        Any[i] = 55;
        Back[i] = 77;
        return;
    }
    float2 xy = float2(-1.05 + 0.3 * px.x, -0.9 + 0.6 * px.y);
    RayDesc r = { float3(xy, 0), 0, float3(0, 0, 1), 100 };
    P p = { 99, 0 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    First[i] = p.prim;
    T[i] = (uint)(p.t * 1000);
    P q = { 99, 0 };
    TraceRay(scene, RAY_FLAG_ACCEPT_FIRST_HIT_AND_END_SEARCH, 0xFF, 0, 1, 0, r, q);
    Any[i] = q.prim;
    if (px.x % 2 == 1) {
        Back[i] = 77;
        return;
    }
    RayDesc b = { float3(xy, 10), 0, float3(0, 0, -1), 100 };
    P s = { 99, 0 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, b, s);
    Back[i] = s.prim;
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) {
    p.prim = PrimitiveIndex();
    p.t = RayTCurrent();
}

[shader("miss")]
void Miss(inout P p) { p.prim = 99; }
//@ expect-buffer: First = 99 1 1 1 1 1 1 99 99 0 0 55 1 1 1 99 99 0 0 0 0 1 1 99 99 0 0 0 0 0 0 99
//@ expect-buffer: Any = 99 1 1 1 1 1 1 99 99 0 0 55 1 1 1 99 99 0 0 0 0 1 1 99 99 0 0 0 0 0 0 99
//@ expect-buffer: Back = 99 77 1 77 1 77 1 77 99 77 0 77 1 77 1 77 99 77 0 77 0 77 1 77 99 77 0 77 0 77 0 77
//@ expect-buffer: T = 0 5000 5000 5000 5000 5000 5000 0 0 5000 5000 0 5000 5000 5000 0 0 5000 5000 5000 5000 5000 5000 0 0 5000 5000 5000 5000 5000 5000 0
