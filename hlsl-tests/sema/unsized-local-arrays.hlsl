//@ test: check
// A local array without a size takes it from its initializer list, which must make whole
// elements; without an initializer it needs a size.
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS() {
    float2 pairs[] = { 1, 2, 3 };
//                   ^^^^^^^^^^^ error[E0233]: 3 initializer values do not make whole `float2` elements (2 values each)
    float lone[];
//        ^^^^ error[E0204]: array size is required here
    float3 ok[] = { float3(1, 2, 3), float3(4, 5, 6) };
    Out[0] = ok[1].z;
}
