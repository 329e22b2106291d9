//@ test: run
//@ dispatch: 2
//@ buffer: Out = 40
// Swizzles of values known only at run time are lane shuffles in generated code, and vectors
// made of lanes are built from the vector they come from: a prefix (`.xy`), permutations
// (`.zyx`, `.wzyx`), repeats (`.xxyy`, `k.xxx`), lanes kept in place (`float4(v.xyz, 1)`,
// `float3(v.xy, s)`) or moved (`float4(v.yzw, v.x)`), of float, uint and bool vectors. Lanes past
// a prefix's length must not reach what reads it: `dot`, `all` and `any` of `v.xy`.
RWStructuredBuffer<float> Out;

[numthreads(2, 1, 1)]
void main(uint3 id : SV_DispatchThreadID) {
    // Thread 0: v = 1 3 5 7, u = 10 20 30; thread 1: v = 2 5 8 12, u = 11 21 31.
    float4 v = float4(id.x + 1, id.x * 2 + 3, id.x * 3 + 5, id.x * 5 + 7);
    uint3 u = uint3(id.x + 10, id.x + 20, id.x + 30);
    bool3 b = bool3(id.x == 0, id.x == 1, true);
    uint o = id.x * 20;
    float2 p = v.xy;
    float3 q = v.zyx;
    float4 r = v.wzyx;
    float4 s = v.xxyy;
    float4 t = float4(v.xyz, 1);
    float4 w = float4(v.yzw, v.x);
    float3 z = float3(v.xy, u.z);
    uint2 uu = u.zx;
    bool2 bb = b.yx;
    float k = v.w;
    float3 kk = k.xxx;
    Out[o + 0] = p.y;   Out[o + 1] = q.x;   Out[o + 2] = q.z;   Out[o + 3] = r.x;
    Out[o + 4] = r.w;   Out[o + 5] = s.y;   Out[o + 6] = s.z;   Out[o + 7] = t.z;
    Out[o + 8] = t.w;   Out[o + 9] = w.x;   Out[o + 10] = w.w;  Out[o + 11] = z.z;
    Out[o + 12] = uu.x; Out[o + 13] = uu.y; Out[o + 14] = bb.x; Out[o + 15] = kk.y;
    Out[o + 16] = dot(p, p);
    Out[o + 17] = all(p < 4);
    Out[o + 18] = any(v.xy > 4);
    Out[o + 19] = z.x + z.y;
}
//@ expect-buffer: Out = 3 5 1 7 1 1 3 5 1 3 1 30 30 10 0 7 10 1 0 4 5 8 2 12 2 2 5 8 1 5 2 31 31 11 1 12 29 0 1 7
