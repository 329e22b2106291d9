//@ test: ir
// A `static const` table of constants is data: sema computes its values into the constant
// image (`constant_image`, here 0.5, -2 and the int 3 converted to float), and `const_init`
// keeps no statement for it.
RWStructuredBuffer<float> Out;
static const float kTable[3] = { 0.5, -2, 3 };

[numthreads(3, 1, 1)]
void CS(uint i : SV_GroupIndex) {
    Out[i] = kTable[i];
}
