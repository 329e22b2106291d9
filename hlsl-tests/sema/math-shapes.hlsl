//@ test: check
// Shape rules of the matrix and out-parameter intrinsics, and `fma` (double only in HLSL).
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
//           ^^^ error[E0211]: `fma` is not supported yet
//           = HLSL defines `fma` for `double` only, and `double` is not supported yet; `mad` is the float form
}
