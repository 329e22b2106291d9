//@ test: check
// HLSL forbids recursion (DXIL FlowNoRecursion); the cycle is named at the call that closes it.
int odd(int n);
int even(int n) { return n == 0 ? 1 : odd(n - 1); }
int odd(int n) { return n == 0 ? 0 : even(n - 1); }
//                                   ^^^^ error[E0307]: recursion is not allowed in HLSL: even → odd → even
