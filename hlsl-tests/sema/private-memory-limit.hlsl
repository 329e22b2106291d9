//@ test: check
// Private memory lives on native stacks, so an entry point's locals, parameters and statics
// along its deepest call chain are bounded (512 KiB, spec/hlsl-subset.md): the error names the
// chain. 100000 floats in Fill plus 40000 in RG (and 20 bytes of other locals, parameters and temporaries) exceed it; the
// shallower Small path and the closest-hit shader's 512 KiB table minus a little fit.
RWStructuredBuffer<float> Out;

float Fill(uint n) {
    float big[100000];
    for (uint i = 0; i < n; i++) {
        big[i] = i;
    }
    return big[n / 2];
}

float Small() {
    float t[4] = { 1, 2, 3, 4 };
    return t[1];
}

[shader("raygeneration")]
void RG() {
//   ^^ error[E0251]: raygeneration shader `RG` needs 560020 bytes of private memory along RG → Fill; at most 524288 are supported
//   = locals, parameters and `static` globals live on the native stack; keep large tables in buffers (or `groupshared` memory in compute shaders)
    float scratch[40000];
    scratch[0] = Small();
    Out[0] = Fill(10) + scratch[0];
}

struct P { float v; };
struct A { float2 b; };

[shader("closesthit")]
void CH(inout P p, A a) {
    float table[131000];
    table[0] = 1;
    p.v = table[0];
}
