// Robust origins for secondary rays (Wächter and Binder, "A Fast and Robust Method for Avoiding
// Self-Intersection", Ray Tracing Gems, chapter 6), written for dxr-run.
//
// A hit point computed as `WorldRayOrigin() + RayTCurrent() * WorldRayDirection()` is off the
// surface by rounding, on either side. A new ray from it with TMin = 0 can hit the surface it
// starts on; a fixed TMin (1e-4) stops working once coordinates are large enough that their ulp
// exceeds it (from about 1e3–1e4). `OffsetRay` moves the point along the geometric normal by a
// few ulps of each coordinate (an integer offset on the float's bits), or by a small fixed
// amount near the origin where ulps vanish, so the new ray starts on the right side at every
// scale; use it with TMin = 0.
//
// `p`: the hit point; `n`: the geometric normal, facing the side the new ray leaves on (flip it
// with the ray direction for transmission).
float3 OffsetRay(float3 p, float3 n) {
    const float kOrigin = 1.0 / 32.0;
    const float kFloatScale = 1.0 / 65536.0;
    const float kIntScale = 256.0;
    int3 of = int3(kIntScale * n.x, kIntScale * n.y, kIntScale * n.z);
    float3 pi = float3(asfloat(asint(p.x) + (p.x < 0 ? -of.x : of.x)),
                       asfloat(asint(p.y) + (p.y < 0 ? -of.y : of.y)),
                       asfloat(asint(p.z) + (p.z < 0 ? -of.z : of.z)));
    return float3(abs(p.x) < kOrigin ? p.x + kFloatScale * n.x : pi.x,
                  abs(p.y) < kOrigin ? p.y + kFloatScale * n.y : pi.y,
                  abs(p.z) < kOrigin ? p.z + kFloatScale * n.z : pi.z);
}
