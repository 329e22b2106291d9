//@ test: run
//@ dispatch: 1
//@ buffer: Out = 3
// `static` member functions have no `this`: called as `S::f()` (and unqualified from the
// struct's other methods), the factory style of real shaders (`GbufferData::create_zero()`);
// `this` as a value copies the object.
RWStructuredBuffer<float> Out;
struct G {
    float a;
    static G create_zero() { G g; g.a = 0; return g; }
    static float twice(float x) { return 2 * x; }
    G with_a(float v) { G r = this; r.a = twice(v); return r; }
};
namespace Shapes {
    struct Disk {
        float r;
        static Disk unit() { Disk d; d.r = 7.5; return d; }
    };
}

[numthreads(1, 1, 1)]
void CS() {
    G g = G::create_zero();
    Out[0] = g.a;                          // 0
    g = g.with_a(G::twice(3));
    Out[1] = g.a;                          // 2 · (2 · 3)
    Out[2] = Shapes::Disk::unit().r;       // 7.5
}
//@ expect-buffer: Out = 0 12 7.5
