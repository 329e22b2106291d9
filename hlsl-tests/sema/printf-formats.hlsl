//@ test: check
// printf's format is checked against its arguments at compile time (E0252).
RWStructuredBuffer<float> Out;
static const uint N = 3;

[numthreads(1, 1, 1)]
void CS() {
    float x = 1.5;
    float3 v = float3(1, 2, 3);
    uint u = 7;
    printf("%d", x);
//               ^ error[E0252]: this conversion takes an integer, not `float` (convert it explicitly)
    printf("%f", u);
//               ^ error[E0252]: this conversion takes a float, not `uint` (convert it explicitly)
    printf("%f", v);
//               ^ error[E0252]: this conversion prints 1 value but the argument has 3 components (use `%v3…`)
    printf("%v2f", v);
//                 ^ error[E0252]: this conversion prints 2 values but the argument has 3 components (use `%v3…`)
    printf("%d %d", u);
//  ^^^^^^^^^^^^^^^^^^ error[E0252]: the `printf` format has 2 conversions but 1 argument follows
    printf("%s", u);
//         ^^^^ error[E0252]: bad `printf` format: `%s` at byte 0: shaders have no strings to print
    printf("50%");
//         ^^^^^ error[E0252]: bad `printf` format: `%` at byte 2 is not a conversion (use %d %i %u %x %X %o %c %f %e %g %a, or %%)
    printf(u);
//         ^ error[E0252]: the first argument of `printf` must be a string literal
    printf("%u %f %v3f %x %d", N, (float)u, v, u, true);
    Out[0] = x;
}
