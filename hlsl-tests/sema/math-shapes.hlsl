//@ test: check
// Shape rules of the matrix and out-parameter intrinsics, and `fma`/`asuint`/`asdouble` on 64-bit values.
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS() {
    float2x3 m = (float2x3)0;
    Out[0] = determinant(m);
//           ^^^^^^^^^^^^^^ error[E0236]: `determinant` needs a square float matrix
    float s;
    sincos(1.0, s);
//  ^^^^^^^^^^^^^^ error[E0234]: `sincos` takes 3 arguments, found 2
    Out[1] = modf(1.5, 2.0);
//                     ^^^ error[E0237]: this argument is `out`: it must be a variable
    Out[2] = fma(1.0, 2.0, 3.0);
//           ^^^^^^^^^^^^^^^^^^ warning[W0002]: implicit conversion from `double` to `float` may lose data
    // On vectors componentwise (double2 here, so the float store narrows).
    Out[3] = fma(float2(1, 2), 2.0, 3.0).x;
//           ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ warning[W0002]: implicit conversion from `double` to `float` may lose data
    uint word = asuint(1.0l);
//              ^^^^^^^^^^^^ error[E0211]: `asuint` on 64-bit operands is not supported yet
//              = `asuint(d, out lo, out hi)` splits a double and `asdouble(lo, hi)` joins one
}
