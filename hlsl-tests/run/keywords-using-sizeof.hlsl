//@ test: run
//@ dispatch: 1
//@ buffer: Out = 4
//@ buffer: Coherent = 1
// Keywords real shaders use that mean nothing on the CPU (`export` on library functions,
// `globallycoherent` on RW resources, `precise`, `[noinline]`, `static inline`), `using
// namespace`, and `sizeof` of types and variables (bytes in memory: DXC's structured-buffer
// layout, a double aligned to 8).
RWStructuredBuffer<float> Out;
globallycoherent RWStructuredBuffer<uint> Coherent;
struct Mixed { float a; double b; };
export float Exported(float x) { return x * 2; }
[noinline] float NoInline(float x) { return x + 1; }
namespace Lights { namespace Sky { float Intensity() { return 3; } } }
using namespace Lights;
static inline float Inl(float x) { return x; }

[numthreads(1, 1, 1)]
void CS() {
    precise float p = 1.0;
    Out[0] = Exported(1) + NoInline(1) + Sky::Intensity() + Inl(p);   // 2 + 2 + 3 + 1
    Mixed m;
    float3x4 t;
    Out[1] = sizeof(float4) + sizeof(Mixed) * 100;               // 16 + 1600
    Out[2] = sizeof(t) + sizeof(m);                              // 48 + 16
    InterlockedAdd(Coherent[0], 5);
    Out[3] = Coherent[0];                                        // 5
}
//@ expect-buffer: Out = 8 1616 64 5
