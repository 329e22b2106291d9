//@ test: check
// A helper reached from two entry points is checked for each: legal from the any-hit entry,
// an error (with the call chain) from the closest-hit entry. Code that only compiles into a
// stage where it is legal is not an error.
struct P { float4 c; };
struct A { float2 b; };
void Shade(inout P p) {
    if (p.c.x > 1) IgnoreHit();
//                 ^^^^^^^^^ error[E0400]: `IgnoreHit` is not available in closesthit: CH → Shade → IgnoreHit
//                 = `IgnoreHit` is available in: anyhit
}
[shader("anyhit")]
void AH(inout P p, A a) { Shade(p); }
[shader("closesthit")]
void CH(inout P p, A a) { Shade(p); }
void NeverCalledFromClosestHit() { IgnoreHit(); }
[shader("anyhit")]
void AH2(inout P p, A a) { NeverCalledFromClosestHit(); }
