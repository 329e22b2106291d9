//@ test: check
// Ray generation and intersection take no parameters; miss and callable one; any-hit and
// closest-hit two.
struct P { float4 c; };
struct A { float2 b; };
[shader("raygeneration")]
void RG(inout P p) { }
//   ^^ error[E0302]: incorrect number of entry parameters: a raygeneration shader takes no parameters

[shader("closesthit")]
void CH(inout P p) { }
//   ^^ error[E0302]: incorrect number of entry parameters: a closesthit shader takes `(inout Payload payload, in Attributes attr)`
