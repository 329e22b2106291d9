//@ test: check
// Errors of templated byte-address access and matrix element names.
ByteAddressBuffer Ro;
RWByteAddressBuffer Rw;
RWStructuredBuffer<float4> Sb;
struct B { bool flag; };

[numthreads(1, 1, 1)]
void CS() {
    Ro.Store<float>(0, 1.0);
//     ^^^^^ error[E0206]: cannot write to `Ro`: a `ByteAddressBuffer` is read-only
    float4 x = Sb.Load<float4>(0);
//                ^^^^ error[E0211]: `.Load<…>()` outside (RW)ByteAddressBuffer is not supported yet
    B b = Rw.Load<B>(0);
//           ^^^^ error[E0211]: `Load<T>` with a `bool` member is not supported yet
    float3x3 m = (float3x3)0;
    float v = m._m00_m33.x;
//              ^^^^^^^^ error[E0224]: invalid matrix member `_m00_m33` on `float3x3`
}
