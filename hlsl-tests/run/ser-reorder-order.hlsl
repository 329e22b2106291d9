//@ test: run
//@ dispatch: 8x1x1
//@ buffer: Slot = 8
//@ buffer: Shader = 8
//@ buffer: Counter = 1
//@ reorder-visible: yes
//@ expect-reorders: 8
// dx::MaybeReorderThread really reorders: the eight threads of one tile wait at it, then go
// on sorted by hits (by shader table index) before misses before NOPs, then by the hint's low
// bit (spec/pipeline.md, "Shader execution reordering"). After the reorder point each thread
// takes the next value of an atomic counter, which shows the order.
//   x:       0      1      2     3    4      5      6     7
//   object:  hit 1  hit 0  miss  NOP  hit 1  hit 0  miss  NOP   (hit N: hit group record N)
//   hint:    3      3      3     3    2      2      2     2     (1 bit taken: 1, 1, …, 0, 0, …)
// Sorted: 5 1 4 0 6 2 7 3, so the counter values per x are 3 1 5 7 2 0 4 6. Invoke then runs
// each object's shader: CH0 = 10, CH1 = 11, the miss shader = 20, nothing for a NOP.
/*@run
[pipeline]
hit_groups = [{ closest_hit = "CH0" }, { closest_hit = "CH1" }]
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
RWStructuredBuffer<uint> Slot;
RWStructuredBuffer<uint> Shader;
RWStructuredBuffer<uint> Counter;
struct P { uint shader; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    uint kind = x % 4;
    RayDesc r = { float3(0.5, -0.25, 0), 0, float3(0, 0, kind == 2 ? -1 : 1), 100 };
    P p = { 0 };
    dx::HitObject h;
    if (kind < 3) {
        // Record 1 for x = 0, 4; record 0 for x = 1, 5.
        h = dx::HitObject::TraceRay(scene, RAY_FLAG_NONE, 0xFF, kind == 0 ? 1 : 0, 1, 0, r, p);
    }
    dx::MaybeReorderThread(h, x < 4 ? 3 : 2, 1);
    uint slot;
    InterlockedAdd(Counter[0], 1, slot);
    Slot[x] = slot;
    dx::HitObject::Invoke(h, p);
    Shader[x] = p.shader;
}

[shader("closesthit")]
void CH0(inout P p, BuiltInTriangleIntersectionAttributes a) { p.shader = 10; }
[shader("closesthit")]
void CH1(inout P p, BuiltInTriangleIntersectionAttributes a) { p.shader = 11; }
[shader("miss")]
void Miss(inout P p) { p.shader = 20; }
//@ expect-buffer: Slot = 3 1 5 7 2 0 4 6
//@ expect-buffer: Shader = 11 10 20 0 11 10 20 0
//@ expect-buffer: Counter = 8
