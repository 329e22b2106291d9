//@ test: run
//@ dispatch: 1
//@ buffer: Out = 3
// Constants in a namespace, defined from each other and used from outside it (filter kernels
// of engine denoisers), and C's `unsigned int`.
namespace FilterKernel {
    static const unsigned int Radius = 1;
    static const unsigned int Width = 1 + 2 * Radius;
    static const float Kernel[Width][Width] = { { 1, 2, 1 }, { 2, 4, 2 }, { 1, 2, 1 } };
}
RWStructuredBuffer<float> Out;

[shader("raygeneration")]
void RG() {
    float diagonal = 0;
    for (unsigned int i = 0; i < FilterKernel::Width; i++) {
        diagonal += FilterKernel::Kernel[i][i];
    }
    Out[0] = diagonal;
    Out[1] = FilterKernel::Width;
    signed int negative = -FilterKernel::Radius;
    Out[2] = negative;
}
//@ expect-buffer: Out = 6 3 -1
