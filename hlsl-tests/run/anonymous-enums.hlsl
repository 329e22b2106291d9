//@ test: run
//@ dispatch: 1
//@ buffer: Out = 2
// Anonymous enums name constants in the enclosing scope (namespaced layouts of groupshared
// memory in engine compute shaders: `namespace Offset { enum { Key = Size::Histogram }; }`).
namespace SMem {
    namespace Size { enum { Histogram = 16 }; }
    namespace Offset { enum { Key = Size::Histogram, Next }; }
}
enum { Top = 3 };
RWStructuredBuffer<float> Out;

[shader("raygeneration")]
void RG() {
    Out[0] = SMem::Offset::Next + Top;
    Out[1] = SMem::Size::Histogram;
}
//@ expect-buffer: Out = 20 16
