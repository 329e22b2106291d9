//@ test: check
// Payloads must be user structs of numeric fields, passed `inout`; attributes `in`, at most
// 32 bytes.
struct P { float4 c; };
struct Big { float4 a; float4 b; float c; };
[shader("miss")]
void M1(inout float4 p) { }
//            ^^^^^^ error[E0303]: the payload of a miss shader must be a user-defined struct of numeric fields

[shader("miss")]
void M2(in P p) { }
//      ^^^^^^ error[E0304]: the payload parameter of a miss shader must be `inout`

[shader("anyhit")]
void AH(inout P p, inout BuiltInTriangleIntersectionAttributes a) { }
//                 ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0305]: the attribute parameter must be `in`

[shader("closesthit")]
void CH(inout P p, Big a) { }
//                 ^^^ error[E0306]: attribute structs may hold at most 32 bytes; `Big` has 36
