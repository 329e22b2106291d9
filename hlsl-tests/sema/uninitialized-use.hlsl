//@ test: check
// W0007: a local declared without an initializer, or an `out` parameter, read before anything
// is written to it (DXC's -Wuninitialized / -Wsometimes-uninitialized). Every path: "is used";
// some paths: "may be used". Any write initialises (a component too); `out`/`inout`
// arguments and TraceRay payloads are writes; what a loop writes counts as written after it.
RWStructuredBuffer<float> Out;

void maybe(out float r, float c) {
    if (c > 0) r = 1;
    Out[3] = r;
//           ^ warning[W0007]: out parameter `r` may be used uninitialized
}

void never(out float q) {
    q += 1;
//  ^^^^^^ warning[W0007]: out parameter `q` is used uninitialized
}

void fill(inout float x) { x = 2; }

[numthreads(1, 1, 1)]
void main() {
    float a;
    float b;
    if (Out[0] > 1) b = 2;
    Out[0] = a + b;
//           ^ warning[W0007]: variable `a` is used uninitialized
//               ^ warning[W0007]: variable `b` may be used uninitialized
    Out[5] = a;
    float3 v;
    v.x = 1;
    Out[1] = v.x;
    float4x2 m;
    for (uint i = 0; i < 4; i++) { m[i] = float2(i, 1); }
    Out[2] = m[3].x;
    float e;
    if (Out[1] > 0) e = 1; else e = 2;
    Out[4] = e;
    float f;
    fill(f);
    float r;
    maybe(r, Out[1]);
    never(r);
    Out[6] = f + r;
}
