//@ test: check
// Resource parameters: an argument that is not a resource binding, and a resource parameter
// on an entry point or a static method (methods may take resources: run/resource-parameters-
// methods-defaults).
StructuredBuffer<float> Data;
RWStructuredBuffer<float> Out;
struct S { static float Read(StructuredBuffer<float> b) { return b[0]; } };
//                           ^^^^^^^^^^^^^^^^^^^^^^^ error[E0202]: resources can be parameters of functions and methods only, not of entry points or static methods

float First(StructuredBuffer<float> b) { return b[0]; }

[numthreads(1, 1, 1)]
void CS() {
    float x = 1;
    Out[0] = First(x);
//           ^^^^^ error[E0235]: no `First` takes these arguments: resource parameters need a resource (a global binding) of the declared kind
    Out[1] = First(Data);
}

[numthreads(1, 1, 1)]
void CS2(StructuredBuffer<float> b) { Out[0] = 1; }
//       ^^^^^^^^^^^^^^^^^^^^^^^ error[E0202]: resources can be parameters of functions and methods only, not of entry points or static methods
