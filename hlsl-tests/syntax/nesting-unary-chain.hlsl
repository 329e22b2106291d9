//@ test: check
// 2^17 unary minus signs in a row (macro-built): E0005 where the chain crosses the limit.
#define U0 - -
#define U1 U0 U0
#define U2 U1 U1
#define U3 U2 U2
#define U4 U3 U3
#define U5 U4 U4
#define U6 U5 U5
#define U7 U6 U6
#define U8 U7 U7
#define U9 U8 U8
#define U10 U9 U9
#define U11 U10 U10
#define U12 U11 U11
#define U13 U12 U12
#define U14 U13 U13
#define U15 U14 U14
#define U16 U15 U15
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS() {
    Out[0] = U16 Out[1];
//           ^^^ error[E0005]: expression or statement nested more than 1024 levels deep
}
