//@ test: check
// Structs with resource members live in private memory only, and a binding itself cannot be
// assigned.
Texture2D<float> T;
struct TexWithLod { Texture2D<float> tex; float lod; };
StructuredBuffer<TexWithLod> Bad;
//^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0210]: `StructuredBuffer` elements must be numeric (scalars, vectors, matrices, or structs and arrays of them)
struct WithScene { RaytracingAccelerationStructure s; };
//                 ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0202]: acceleration structures cannot be struct fields
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS() {
    TexWithLod a;
    a.tex = T;
    T = a.tex;
//  ^ error[E0226]: cannot assign to a resource binding
    Out[0] = a.tex.Load(int3(0, 0, 0));
}
