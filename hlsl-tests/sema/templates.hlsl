//@ test: check
// Function template errors: conflicting deductions, a parameter nothing deduces, too many
// template arguments, a constant where a type belongs and a type where a constant belongs; a
// struct template
// with the wrong number of arguments; a struct template containing itself; a recursive template
// (HLSL forbids recursion); one whose instances keep asking for bigger ones.
template<typename T> T Pick(bool c, T a, T b) { return c ? a : b; }
template<typename T> T Zero() { return (T)0; }
template<uint N> float Scaled(float x) { return x * N; }
template<typename T> struct Box { T v; };
template<typename T> struct Chain { Chain<T> next; T v; };
//                          ^^^^^ error[E0203]: `Chain<float>` contains itself
template<typename T> T Forever(T x) { return Forever(x); }
//                                           ^^^^^^^ error[E0307]: recursion is not allowed in HLSL: Forever<float> → Forever<float>
template<typename T> void Grow(T x) { Box<T> b; b.v = x; Grow(b); }
//                        ^^^^ error[E0246]: instantiating `Grow` nests more than 64 templates deep
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS() {
    Out[0] = Pick(true, 1, 2.0);
//           ^^^^ error[E0246]: template parameter `T` of `Pick` is deduced as both `int` and `float`
    Out[1] = Zero();
//           ^^^^ error[E0246]: cannot deduce template parameter `T` of `Zero`: give it as `Zero<…>(…)`
    Out[2] = Zero<float, int>();
//           ^^^^ error[E0246]: `Zero` takes 1 template argument, found 2
    Out[3] = Zero<4>();
//                ^ error[E0246]: this template parameter is a type: give a type
    Out[6] = Scaled<float>(2.0);
//                  ^^^^^ error[E0246]: this template parameter is a constant: give a constant integer
    Box<float, int> b;
//  ^^^^^^^^^^^^^^^ error[E0246]: `Box` takes 1 template argument, found 2
    Box<float> c;
    c.v = 1;
    Out[4] = c.v;
    Chain<float> loop;
    Out[5] = Forever(1.0);
    Grow(1.0);
}
