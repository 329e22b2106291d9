//@ test: check
// Function prototypes: a declaration whose definition follows (or never comes, if nothing an
// entry runs calls it; DXC links only what entries reach).
float Later(float x);
float NeverDefined(float x);
float Helper(float x) { return Later(x) + 1; }
float Unused(float x) { return NeverDefined(x); }
float Missing(float x);

float Later(float x) { return 2 * x; }

RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS() {
    Out[0] = Helper(1) + Missing(2);
//                       ^^^^^^^ error[E0253]: `Missing` is declared but never defined
}
