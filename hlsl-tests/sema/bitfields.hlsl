//@ test: check
// Bitfields are 32-bit integer struct fields of 1 to 32 bits; initializer lists of structs with
// bitfields are not supported yet (their storage words are not leaves of their own).
RWStructuredBuffer<uint> Out;
struct Flags {
    uint a : 33;
//           ^^ error[E0210]: bitfield `a` has 33 bits; a 32-bit field takes 1 to 32
    float f : 3;
//        ^^^^^ error[E0210]: bitfield `f` must be a 32-bit `uint` or `int`
    uint b : 3;
};
static uint g : 4;
//              ^ error[E0211]: a bitfield outside a struct: `g`
//              = bitfields are struct fields (HLSL 2021)

[numthreads(1, 1, 1)]
void CS() {
    Flags x = { 1 };
//            ^^^^^ error[E0211]: initializer lists for `Flags`, which has bitfields, are not supported yet
//            = zero it with `(T)0` and assign the fields
    Flags y = (Flags)0;
    y.b = 5;
    Out[0] = y.b + x.b;
}
