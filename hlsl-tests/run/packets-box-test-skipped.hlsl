//@ test: run
//@ dispatch: 16x16x1
//@ buffer: Prim = 256
//@ expect-packet-rays: 224
// A round whose rays all enter the structure's box stops testing them against the box before
// they wait (spec/pipeline.md, "Packets"): one 16×16 tile traces one ray a thread along +z at a
// quad of two triangles (z = 5, x and y in [-1, 1]; 0 above the diagonal y = x, 1 below) from
// x = -0.9 + 0.12·i, y = -0.93 + 0.12·j (never on the diagonal). The 32 rays of the first 4
// blocks (rows 0 and 1) all enter the box, so the round's later rays wait untested; rows 14
// and 15 aim at x = 5 + i, past the box, and so wait and miss in their packets' walks
// (7: not walked, not counted). The 224 rays of rows 0 to 13 hit: the prim + 1.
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
RWStructuredBuffer<uint> Prim;
struct P { uint prim; };

[shader("raygeneration")]
void RG() {
    uint2 px = DispatchRaysIndex().xy;
    float2 xy = px.y < 14 ? float2(-0.9 + 0.12 * px.x, -0.93 + 0.12 * px.y)
                          : float2(5.0 + px.x, 0.0);
    RayDesc r = { float3(xy, 0), 0, float3(0, 0, 1), 100 };
    P p = { 9 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    Prim[px.y * 16 + px.x] = p.prim;
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.prim = PrimitiveIndex() + 1; }

[shader("miss")]
void Miss(inout P p) { p.prim = 7; }
//@ expect-buffer: Prim = 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 1 2 2 2 2 2 2 2 2 2 2 2 2 2 2 2 1 1 2 2 2 2 2 2 2 2 2 2 2 2 2 2 1 1 1 2 2 2 2 2 2 2 2 2 2 2 2 2 1 1 1 1 2 2 2 2 2 2 2 2 2 2 2 2 1 1 1 1 1 2 2 2 2 2 2 2 2 2 2 2 1 1 1 1 1 1 2 2 2 2 2 2 2 2 2 2 1 1 1 1 1 1 1 2 2 2 2 2 2 2 2 2 1 1 1 1 1 1 1 1 2 2 2 2 2 2 2 2 1 1 1 1 1 1 1 1 1 2 2 2 2 2 2 2 1 1 1 1 1 1 1 1 1 1 2 2 2 2 2 2 1 1 1 1 1 1 1 1 1 1 1 2 2 2 2 2 1 1 1 1 1 1 1 1 1 1 1 1 2 2 2 2 1 1 1 1 1 1 1 1 1 1 1 1 1 2 2 2 7 7 7 7 7 7 7 7 7 7 7 7 7 7 7 7 7 7 7 7 7 7 7 7 7 7 7 7 7 7 7 7
