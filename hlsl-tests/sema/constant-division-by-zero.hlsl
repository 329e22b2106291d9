//@ test: check
// DXC's check: integer `/` and `%` by a constant 0 are errors (a literal or a constant
// expression); float division by 0 is infinity and fine, and a divisor known only at run time
// follows D3D's rule (0xFFFFFFFF).
RWStructuredBuffer<int> Out;
static const int kZero = 2 - 2;

[numthreads(1, 1, 1)]
void CS() {
    Out[0] = 7 / 0;
//               ^ error[E0254]: integer division by zero
    Out[1] = Out[2] % kZero;
//                    ^^^^^ error[E0254]: integer division by zero
    int q = Out[6];
    q /= 0;
//       ^ error[E0254]: integer division by zero
    Out[3] = (int)(1.0 / 0.0) + q;
    Out[4] = 5 / Out[5];
}
