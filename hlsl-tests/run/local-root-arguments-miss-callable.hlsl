//@ test: run
//@ size: 4x1
// Local root arguments in miss and callable records (fact sheet §10): the miss table holds the
// same shader twice with different record constants, and so does the callable table. Every ray
// misses (no scene geometry); pixel x uses MissShaderIndex x % 2 and CallShader index x / 2.
// Ray generation has no record and reads the global `Shade` binding ([cbuffer]).
/*@run
[pipeline]
miss = [
    { shader = "Miss", local = { tint = [1.0, 0.0, 0.0] } },
    { shader = "Miss", local = { tint = [0.0, 1.0, 0.0] } },
]
callables = [
    { shader = "Scale", local = { factor = 10.0 } },
    { shader = "Scale", local = { factor = 100.0 } },
]
[cbuffer]
tint = [0.0, 0.0, 1.0]
factor = 2.0
[scene]
positions = [[0.0, 0.0, -5.0], [0.0, 0.1, -5.0], [0.1, 0.0, -5.0]]
indices = [[0, 1, 2]]
*/
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
cbuffer MissRecord { float3 tint; };
cbuffer CallRecord { float factor; };
struct P { float4 c; };
struct Param { float v; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r = { float3(0, 0, 0), 0.0, float3(0, 0, 1), 100.0 };
    P p = { float4(0, 0, 0, 0) };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, x % 2, r, p);
    Param q = { 1.0 };
    CallShader(x / 2, q);
    outTex[DispatchRaysIndex().xy] = float4(p.c.xyz, q.v + factor);
}

[shader("miss")]
void Miss(inout P p) { p.c = float4(tint, 0); }

[shader("callable")]
void Scale(inout Param q) { q.v *= factor; }
//@ expect-pixel: 0 0 = 1 0 0 12
//@ expect-pixel: 1 0 = 0 1 0 12
//@ expect-pixel: 2 0 = 1 0 0 102
//@ expect-pixel: 3 0 = 0 1 0 102
