//@ test: check
// Operators HLSL 2021 does not let a struct overload, free operator functions, and a struct
// used with an operator it does not define.
RWStructuredBuffer<float> Out;

struct V {
    float x;
    V operator+(V o) { V r = { x + o.x }; return r; }
    bool operator&&(V o) { return x != 0 && o.x != 0; }
//       ^^^^^^^^^^ error[E0211]: `operator&&` cannot be declared: HLSL does not allow overloading `&&` and `||`
};

static V operator*(V a, V b) { V r = { a.x * b.x }; return r; }
//       ^^^^^^^^^ error[E0211]: `operator*` cannot be declared: HLSL 2021 overloads operators as struct members only

[numthreads(1, 1, 1)]
void CS() {
    V a = { 1 };
    V b = a + a;
    V c = a - b;
//        ^^^^^ error[E0221]: `V` defines no `operator-`
    Out[0] = b.x + c.x;
}
