//! Ray/triangle tests: the watertight default with its tie rule, a faster non-watertight test
//! and an f64 reference (spec/precision.md, "Ray/triangle intersection").

use glam::{DVec3, Vec3A};

/// Which ray/triangle test decides hits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum TriangleTest {
    /// Woop–Benthin–Wald with edge functions evaluated exactly (f64 products of the sheared f32
    /// coordinates) and a tie rule for edge functions that are exactly zero: a ray through an
    /// edge or vertex shared inside one mesh hits exactly one of its triangles.
    #[default]
    Watertight,
    /// Möller–Trumbore in f32: faster, not watertight (rays through edges and vertices may miss
    /// every incident triangle or hit several).
    Fast,
    /// The watertight test with the ray setup and the shear also in f64: the accuracy reference.
    Reference,
}

impl TriangleTest {
    /// The name used by run files and the command line.
    pub fn name(self) -> &'static str {
        match self {
            TriangleTest::Watertight => "watertight",
            TriangleTest::Fast => "fast",
            TriangleTest::Reference => "reference",
        }
    }

    /// Parses [`TriangleTest::name`].
    pub fn from_name(s: &str) -> Option<TriangleTest> {
        [
            TriangleTest::Watertight,
            TriangleTest::Fast,
            TriangleTest::Reference,
        ]
        .into_iter()
        .find(|t| t.name() == s)
    }
}

/// A triangle hit as the tests report it: `(t, barycentrics, front_face)`.
pub type TriHit = (f32, [f32; 2], bool);

/// The per-ray part of the watertight test (axis permutation and shear), computed once per ray
/// and object space rather than once per triangle.
#[derive(Clone, Copy, Debug)]
pub struct ShearedRay {
    origin: Vec3A,
    dir: Vec3A,
    k: [usize; 3],
    s: [f32; 3],
}

impl ShearedRay {
    /// Prepares `origin + t·dir`. `dir` must not be zero.
    pub fn new(origin: Vec3A, dir: Vec3A) -> ShearedRay {
        let d = dir.to_array();
        let [kx, ky, kz] = shear_axes(d.map(f64::from));
        ShearedRay {
            origin,
            dir,
            k: [kx, ky, kz],
            s: [dir[kx] / dir[kz], dir[ky] / dir[kz], 1.0 / dir[kz]],
        }
    }

    /// The test selected by `test`.
    #[inline]
    pub fn intersect_with(
        &self,
        test: TriangleTest,
        tmin: f32,
        tmax: f32,
        v: &[Vec3A; 3],
    ) -> Option<TriHit> {
        match test {
            TriangleTest::Watertight => self.intersect(tmin, tmax, v),
            TriangleTest::Fast => moller_trumbore(self.origin, self.dir, tmin, tmax, v),
            TriangleTest::Reference => reference(self.origin, self.dir, tmin, tmax, v),
        }
    }

    /// The watertight test with the DXR extent rule `tmin < t < tmax`.
    #[inline]
    pub fn intersect(&self, tmin: f32, tmax: f32, v: &[Vec3A; 3]) -> Option<TriHit> {
        // Lanes picked from arrays by index (`& 3` proves the index in bounds): glam's `Index`
        // on a vector is a branch per lane read, a third of this test's instructions.
        let [kx, ky, kz] = self.k.map(|k| k & 3);
        let [sx, sy, sz] = self.s;
        let a = (v[0] - self.origin).extend(0.0).to_array();
        let b = (v[1] - self.origin).extend(0.0).to_array();
        let c = (v[2] - self.origin).extend(0.0).to_array();
        // A shared vertex gets the same sheared coordinates in every triangle that uses it, and
        // the f64 products of f32 values are exact, so each edge function's sign is exact and
        // an edge is split between its two triangles the same way from both sides.
        let p = [
            (a[kx] - sx * a[kz], a[ky] - sy * a[kz]),
            (b[kx] - sx * b[kz], b[ky] - sy * b[kz]),
            (c[kx] - sx * c[kz], c[ky] - sy * c[kz]),
        ];
        let (u, vv, w, det) = edge_functions(p.map(|(x, y)| (x as f64, y as f64)))?;
        let t_scaled = u * (sz * a[kz]) as f64 + vv * (sz * b[kz]) as f64 + w * (sz * c[kz]) as f64;
        finish(vv, w, det, t_scaled, tmin, tmax)
    }
}

/// Eight rays' [`ShearedRay`]s as lanes, for testing one triangle against all of them at once
/// ([`ShearedPacket::intersect`]); only for rays that share their shear axes.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, Debug)]
pub(crate) struct ShearedPacket {
    origin: [[f32; 8]; 3],
    s: [[f32; 8]; 3],
    k: [usize; 3],
}

/// What [`ShearedPacket::intersect`] found, lane by lane.
#[cfg(target_arch = "x86_64")]
pub(crate) struct Hits8 {
    pub(crate) t: [f32; 8],
    pub(crate) b1: [f32; 8],
    pub(crate) b2: [f32; 8],
    /// Lanes whose hit is a front face.
    pub(crate) front: u8,
    /// Lanes that hit.
    pub(crate) hit: u8,
}

#[cfg(target_arch = "x86_64")]
impl ShearedPacket {
    /// The lanes, or `None` when their shear axes differ: what [`ShearedPacket::from_lanes`]
    /// must make, which the tests compare it with.
    #[cfg(test)]
    pub(crate) fn new(rays: &[ShearedRay; 8]) -> Option<ShearedPacket> {
        let k = rays[0].k;
        if rays.iter().any(|r| r.k != k) {
            return None;
        }
        let lanes =
            |f: &dyn Fn(&ShearedRay) -> f32| -> [f32; 8] { std::array::from_fn(|i| f(&rays[i])) };
        Some(ShearedPacket {
            origin: [
                lanes(&|r| r.origin.x),
                lanes(&|r| r.origin.y),
                lanes(&|r| r.origin.z),
            ],
            s: [lanes(&|r| r.s[0]), lanes(&|r| r.s[1]), lanes(&|r| r.s[2])],
            k,
        })
    }

    /// The lanes of rays `origin[k] + t·dir[k]` as [`ShearedPacket::new`] makes them from their
    /// [`ShearedRay`]s, bit for bit, or `None` where it would be: the axes chosen by lane-wise
    /// comparisons (those of `shear_axes`, exact in f32 as in f64), `s` by three lane-wise
    /// divisions.
    ///
    /// # Safety
    /// The CPU must have AVX2.
    #[target_feature(enable = "avx2")]
    pub(crate) unsafe fn from_lanes(
        origin: &[[f32; 8]; 3],
        dir: &[[f32; 8]; 3],
    ) -> Option<ShearedPacket> {
        use std::arch::x86_64::*;
        // SAFETY (loads and stores): whole arrays of 8.
        let d = dir.map(|a| unsafe { _mm256_loadu_ps(a.as_ptr()) });
        let abs = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fff_ffff));
        let ad = d.map(|x| _mm256_and_ps(x, abs));
        let gt = |a: __m256, b: __m256| _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_GT_OQ>(a, b));
        let (x_y, x_z, y_z) = (gt(ad[0], ad[1]), gt(ad[0], ad[2]), gt(ad[1], ad[2]));
        // `shear_axes`: x where |x| > |y| and |x| > |z|, y where not |x| > |y| but |y| > |z|,
        // z otherwise.
        let (on_x, on_y) = (x_y & x_z, !x_y & y_z & 0xff);
        let kz = match (on_x, on_y) {
            (0xff, _) => 0,
            (_, 0xff) => 1,
            (0, 0) => 2,
            _ => return None,
        };
        let neg = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LT_OQ>(d[kz], _mm256_setzero_ps()));
        let (kx, ky) = ((kz + 1) % 3, (kz + 2) % 3);
        let k = match neg {
            0 => [kx, ky, kz],
            0xff => [ky, kx, kz],
            _ => return None,
        };
        let mut s = [[0.0f32; 8]; 3];
        let div = |a: __m256, b: __m256, out: &mut [f32; 8]| unsafe {
            _mm256_storeu_ps(out.as_mut_ptr(), _mm256_div_ps(a, b))
        };
        div(d[k[0]], d[kz], &mut s[0]);
        div(d[k[1]], d[kz], &mut s[1]);
        div(_mm256_set1_ps(1.0), d[kz], &mut s[2]);
        Some(ShearedPacket {
            origin: *origin,
            s,
            k,
        })
    }

    /// [`ShearedRay::intersect`] of the lanes in `lanes` with triangle `v`, each lane with its
    /// own extent: the same operations in the same order (f32 lanes for the shear, f64 lanes for
    /// the edge functions and `t`), so each lane's answer is its own test's, bit for bit. Lanes
    /// outside `lanes` may or may not be tested.
    #[inline]
    pub(crate) fn intersect(
        &self,
        lanes: u8,
        tmin: &[f32; 8],
        tmax: &[f32; 8],
        v: &[Vec3A; 3],
    ) -> Hits8 {
        // SAFETY: packets are only built where the CPU has AVX2 (`TriangleBlas::hits_packet`).
        unsafe { self.intersect_avx2(lanes, tmin, tmax, v) }
    }

    #[target_feature(enable = "avx2")]
    fn intersect_avx2(&self, lanes: u8, tmin: &[f32; 8], tmax: &[f32; 8], v: &[Vec3A; 3]) -> Hits8 {
        use std::arch::x86_64::*;
        let [kx, ky, kz] = self.k;
        // SAFETY (every load and store here): whole arrays of 8, or 4 lanes from lane 0 or 4.
        let ld = |a: &[f32; 8]| unsafe { _mm256_loadu_ps(a.as_ptr()) };
        let (sx, sy, sz) = (ld(&self.s[0]), ld(&self.s[1]), ld(&self.s[2]));
        // (x − sx·z, y − sy·z, sz·z) of a vertex relative to each lane's origin.
        let proj = |q: &Vec3A| {
            let q = q.to_array();
            let rel = |a: usize| _mm256_sub_ps(_mm256_set1_ps(q[a]), ld(&self.origin[a]));
            let (x, y, z) = (rel(kx), rel(ky), rel(kz));
            (
                _mm256_sub_ps(x, _mm256_mul_ps(sx, z)),
                _mm256_sub_ps(y, _mm256_mul_ps(sy, z)),
                _mm256_mul_ps(sz, z),
            )
        };
        let (a, b, c) = (proj(&v[0]), proj(&v[1]), proj(&v[2]));
        // Most lanes miss most triangles they are tested against, and most of them can be told
        // in f32: rounding is monotonic, so `qx·py > qy·px` exactly wherever their f32 products
        // compare so (and `<` likewise), and an f32 edge function `fl(qx·py) − fl(qy·px)` that
        // is not zero (nor NaN) has the exact sign, which the f64 edge function has too, with no
        // tie rule involved. A lane with one edge function positive and one negative in f32
        // misses; a half whose lanes all do skips the f64 test.
        let unsure = {
            let zero = _mm256_setzero_ps();
            // (positive, negative) of E(q, p) = qx·py − qy·px, in f32.
            let sign = |qx: __m256, qy: __m256, px: __m256, py: __m256| {
                let e = _mm256_sub_ps(_mm256_mul_ps(qx, py), _mm256_mul_ps(qy, px));
                (
                    _mm256_cmp_ps::<_CMP_GT_OQ>(e, zero),
                    _mm256_cmp_ps::<_CMP_LT_OQ>(e, zero),
                )
            };
            let (pu, nu) = sign(c.0, c.1, b.0, b.1);
            let (pv, nv) = sign(a.0, a.1, c.0, c.1);
            let (pw, nw) = sign(b.0, b.1, a.0, a.1);
            let miss = _mm256_and_ps(
                _mm256_or_ps(_mm256_or_ps(pu, pv), pw),
                _mm256_or_ps(_mm256_or_ps(nu, nv), nw),
            );
            !(_mm256_movemask_ps(miss) as u8) & lanes
        };
        let zero = _mm256_setzero_pd();
        let mut t = [0.0f32; 8];
        let mut b1 = [0.0f32; 8];
        let mut b2 = [0.0f32; 8];
        let (mut front, mut hit) = (0u8, 0u8);
        for half in 0..2 {
            if (unsure >> (4 * half)) & 0xf == 0 {
                continue;
            }
            // Lanes 4·half … 4·half + 3 in f64 (exact conversions).
            let wide = |x: __m256| {
                _mm256_cvtps_pd(if half == 0 {
                    _mm256_castps256_ps128(x)
                } else {
                    _mm256_extractf128_ps::<1>(x)
                })
            };
            let (ax, ay, az) = (wide(a.0), wide(a.1), wide(a.2));
            let (bx, by, bz) = (wide(b.0), wide(b.1), wide(b.2));
            let (cx, cy, cz) = (wide(c.0), wide(c.1), wide(c.2));
            // `edge_functions`' E(q, p) and its tie-rule sign.
            let edge = |qx: __m256d, qy: __m256d, px: __m256d, py: __m256d| {
                let e = _mm256_sub_pd(_mm256_mul_pd(qx, py), _mm256_mul_pd(qy, px));
                let alt = _mm256_blendv_pd(
                    _mm256_sub_pd(px, qx),
                    _mm256_sub_pd(qy, py),
                    _mm256_cmp_pd::<_CMP_NEQ_UQ>(qy, py),
                );
                let sign = _mm256_blendv_pd(alt, e, _mm256_cmp_pd::<_CMP_NEQ_UQ>(e, zero));
                (e, _mm256_cmp_pd::<_CMP_LT_OQ>(sign, zero))
            };
            let (u, nu) = edge(cx, cy, bx, by);
            let (vv, nv) = edge(ax, ay, cx, cy);
            let (w, nw) = edge(bx, by, ax, ay);
            let det = _mm256_add_pd(_mm256_add_pd(u, vv), w);
            let inside = _mm256_andnot_pd(
                _mm256_or_pd(_mm256_xor_pd(nu, nv), _mm256_xor_pd(nu, nw)),
                _mm256_cmp_pd::<_CMP_NEQ_UQ>(det, zero),
            );
            let t_scaled = _mm256_add_pd(
                _mm256_add_pd(_mm256_mul_pd(u, az), _mm256_mul_pd(vv, bz)),
                _mm256_mul_pd(w, cz),
            );
            // `finish`.
            let inv = _mm256_div_pd(_mm256_set1_pd(1.0), det);
            let th = _mm256_cvtpd_ps(_mm256_mul_pd(t_scaled, inv));
            let lo = 4 * half;
            let (tmin4, tmax4) = unsafe {
                (
                    _mm_loadu_ps(tmin[lo..].as_ptr()),
                    _mm_loadu_ps(tmax[lo..].as_ptr()),
                )
            };
            let within = _mm_and_ps(_mm_cmpgt_ps(th, tmin4), _mm_cmplt_ps(th, tmax4));
            // The f32 verdicts stand in the half tested in f64 too (they agree with it there;
            // taking them keeps the filter's soundness visible to the tests).
            let mask = _mm_movemask_ps(within)
                & _mm256_movemask_pd(inside)
                & ((unsure >> lo) & 0xf) as i32;
            hit |= (mask as u8) << lo;
            front |=
                ((_mm256_movemask_pd(_mm256_cmp_pd::<_CMP_GT_OQ>(det, zero)) & mask) as u8) << lo;
            let (bv, bw) = (
                _mm256_cvtpd_ps(_mm256_mul_pd(vv, inv)),
                _mm256_cvtpd_ps(_mm256_mul_pd(w, inv)),
            );
            unsafe {
                _mm_storeu_ps(t[lo..].as_mut_ptr(), th);
                _mm_storeu_ps(b1[lo..].as_mut_ptr(), bv);
                _mm_storeu_ps(b2[lo..].as_mut_ptr(), bw);
            }
        }
        Hits8 {
            t,
            b1,
            b2,
            front,
            hit,
        }
    }
}

/// The watertight test's axes `[kx, ky, kz]` for direction `d`: `kz` the dominant axis, `kx`,
/// `ky` the next two, swapped when `d[kz] < 0` so the projected winding does not depend on the
/// direction's sign along `kz`.
fn shear_axes(d: [f64; 3]) -> [usize; 3] {
    let ad = d.map(f64::abs);
    let kz = if ad[0] > ad[1] {
        if ad[0] > ad[2] {
            0
        } else {
            2
        }
    } else if ad[1] > ad[2] {
        1
    } else {
        2
    };
    let (kx, ky) = ((kz + 1) % 3, (kz + 2) % 3);
    if d[kz] < 0.0 {
        [ky, kx, kz]
    } else {
        [kx, ky, kz]
    }
}

/// The edge functions `(U, V, W, U + V + W)` of the projected triangle at the ray (the 2D
/// origin), or `None` when the ray misses it or it is degenerate in projection. An edge function
/// that is exactly zero takes the sign it would have with the ray moved by `(ε, ε²)` for an
/// infinitesimal ε (a symbolic perturbation, the rasterizer's top-left rule in general form): a
/// shared edge or vertex goes to exactly one of the triangles a manifold mesh has around it, the
/// same one whatever the winding.
#[inline]
fn edge_functions(p: [(f64, f64); 3]) -> Option<(f64, f64, f64, f64)> {
    let [(ax, ay), (bx, by), (cx, cy)] = p;
    // E(q, p) = qx·py − qy·px is the edge function of edge p → q; moving the ray by δ adds
    // (qy − py)·δx + (px − qx)·δy. For sheared f32 coordinates the products and differences
    // are exact in f64.
    let edge = |qx: f64, qy: f64, px: f64, py: f64| -> (f64, f64) {
        let e = qx * py - qy * px;
        let sign = if e != 0.0 {
            e
        } else if qy != py {
            qy - py
        } else {
            px - qx
        };
        (e, sign)
    };
    // Signs are never 0 after the tie rule: the ray is inside iff all three agree, and most
    // triangles are rejected after two.
    let (u, su) = edge(cx, cy, bx, by);
    let (v, sv) = edge(ax, ay, cx, cy);
    if (su < 0.0) != (sv < 0.0) {
        return None;
    }
    let (w, sw) = edge(bx, by, ax, ay);
    if (su < 0.0) != (sw < 0.0) {
        return None;
    }
    let det = u + v + w;
    if det == 0.0 {
        return None;
    }
    Some((u, v, w, det))
}

/// `t` and barycentrics from the edge functions; front faces have `det > 0` (clockwise as seen
/// from the origin in the left-handed convention, fact sheet §5.7).
#[inline]
fn finish(v: f64, w: f64, det: f64, t_scaled: f64, tmin: f32, tmax: f32) -> Option<TriHit> {
    let inv = 1.0 / det;
    let t = (t_scaled * inv) as f32;
    if !(t > tmin && t < tmax) {
        return None;
    }
    Some((t, [(v * inv) as f32, (w * inv) as f32], det > 0.0))
}

/// The watertight test for a single ray and triangle (prefer [`ShearedRay`] for many).
pub fn intersect_triangle(
    origin: Vec3A,
    dir: Vec3A,
    tmin: f32,
    tmax: f32,
    v: [Vec3A; 3],
) -> Option<TriHit> {
    ShearedRay::new(origin, dir).intersect(tmin, tmax, &v)
}

/// Möller–Trumbore in f32 (not watertight).
#[inline]
fn moller_trumbore(o: Vec3A, d: Vec3A, tmin: f32, tmax: f32, v: &[Vec3A; 3]) -> Option<TriHit> {
    let e1 = v[1] - v[0];
    let e2 = v[2] - v[0];
    let pv = d.cross(e2);
    let det = e1.dot(pv);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let tv = o - v[0];
    let b1 = tv.dot(pv) * inv;
    if !(0.0..=1.0).contains(&b1) {
        return None;
    }
    let qv = tv.cross(e1);
    let b2 = d.dot(qv) * inv;
    if b2 < 0.0 || b1 + b2 > 1.0 {
        return None;
    }
    let t = e2.dot(qv) * inv;
    if !(t > tmin && t < tmax) {
        return None;
    }
    // det = e1 · (d × e2) = −(e1 × e2) · d: front (n · d < 0) ⇔ det > 0.
    Some((t, [b1, b2], det > 0.0))
}

/// The watertight test with every step in f64 (vertices and ray converted exactly).
fn reference(o: Vec3A, d: Vec3A, tmin: f32, tmax: f32, v: &[Vec3A; 3]) -> Option<TriHit> {
    let o = DVec3::from(o.to_array().map(f64::from));
    let d = DVec3::from(d.to_array().map(f64::from));
    let [kx, ky, kz] = shear_axes(d.to_array());
    let (sx, sy, sz) = (d[kx] / d[kz], d[ky] / d[kz], 1.0 / d[kz]);
    let rel = v.map(|p| DVec3::from(p.to_array().map(f64::from)) - o);
    let proj = |p: DVec3| (p[kx] - sx * p[kz], p[ky] - sy * p[kz]);
    let (u, vv, w, det) = edge_functions(rel.map(proj))?;
    let t_scaled = u * sz * rel[0][kz] + vv * sz * rel[1][kz] + w * sz * rel[2][kz];
    finish(vv, w, det, t_scaled, tmin, tmax)
}

/// Whether a triangle is degenerate: its three vertices are collinear (the cross product of the
/// edge vectors, in f64, is zero). DXR never reports a hit on one (fact sheet §6).
pub fn is_degenerate(v: &[Vec3A; 3]) -> bool {
    let p = v.map(|p| DVec3::from(p.to_array().map(f64::from)));
    (p[1] - p[0]).cross(p[2] - p[0]) == DVec3::ZERO
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `ShearedPacket::from_lanes` makes what `ShearedPacket::new` makes of the lanes' own
    /// `ShearedRay`s, bit for bit, or `None` with it: on directions with equal magnitudes on two
    /// or three axes, zeros of both signs, NaN and infinities, mixed with ordinary ones.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn packets_from_lanes_are_packets_from_rays() {
        if !std::is_x86_feature_detected!("avx2") {
            eprintln!("skipped: the packet test needs AVX2");
            return;
        }
        let mut rng = crate::stress::Rng::new(0x853c_49e6_748f_ea9b);
        let mut next = || rng.next_u64();
        let special = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            f32::NAN,
            f32::INFINITY,
            -f32::INFINITY,
        ];
        let (mut made, mut compared) = (0, 0);
        for round in 0..20000 {
            let base = [0, 1, 2].map(|_| (next() >> 40) as f32 / (1u32 << 23) as f32 - 1.0);
            let mut dir = [[0.0f32; 8]; 3];
            let mut origin = [[0.0f32; 8]; 3];
            for k in 0..8 {
                for a in 0..3 {
                    let r = next();
                    dir[a][k] = match (round % 4, r % 16) {
                        // Mostly one direction for all lanes, a lane or two changed.
                        (0, _) => base[a],
                        (1, 0..=2) => special[(r >> 8) as usize % special.len()],
                        (1, _) => base[a] + (r >> 40) as f32 / (1u32 << 30) as f32,
                        (2, _) => special[(r >> 8) as usize % special.len()],
                        _ => base[a] * if r % 2 == 0 { 1.0 } else { -1.0 },
                    };
                    origin[a][k] = (r >> 45) as f32 / 1024.0;
                }
            }
            let rays: [ShearedRay; 8] = std::array::from_fn(|k| {
                ShearedRay::new(
                    Vec3A::new(origin[0][k], origin[1][k], origin[2][k]),
                    Vec3A::new(dir[0][k], dir[1][k], dir[2][k]),
                )
            });
            let want = ShearedPacket::new(&rays);
            // SAFETY: the CPU has AVX2.
            let got = unsafe { ShearedPacket::from_lanes(&origin, &dir) };
            let bits = |p: &ShearedPacket| {
                (
                    p.k,
                    p.s.map(|l| l.map(f32::to_bits)),
                    p.origin.map(|l| l.map(f32::to_bits)),
                )
            };
            assert_eq!(
                got.as_ref().map(bits),
                want.as_ref().map(bits),
                "round {round}: {dir:?}"
            );
            made += got.is_some() as u32;
            compared += 1;
        }
        assert!(
            made > compared / 5 && made < compared,
            "{made} of {compared} made"
        );
    }

    /// The lanes of a packet test answer what each lane's own test does, bit for bit: on rays
    /// aimed exactly at shared vertices and edges (where the tie rule decides), at random, and
    /// with extents that end just before or just after the hit.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn packet_lanes_are_single_tests_bit_for_bit() {
        if !std::is_x86_feature_detected!("avx2") {
            eprintln!("skipped: the packet test needs AVX2");
            return;
        }
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f32 / (1u64 << 53) as f32 * 2.0 - 1.0
        };
        // A fan of triangles around a shared vertex, on a small grid so that vertices, edge
        // midpoints and centres are exact in f32.
        let c = Vec3A::new(0.25, -0.5, 2.0);
        let ring: Vec<Vec3A> = (0..6)
            .map(|i| {
                c + Vec3A::new(
                    [1.0, 0.5, -0.5, -1.0, -0.5, 0.5][i],
                    [0.0, 1.0, 1.0, 0.0, -1.0, -1.0][i],
                    [0.0, 0.25, -0.25, 0.5, 0.0, -0.5][i],
                )
            })
            .collect();
        let tris: Vec<[Vec3A; 3]> = (0..6).map(|i| [c, ring[i], ring[(i + 1) % 6]]).collect();
        let mut targets = vec![c];
        for i in 0..6 {
            targets.push(ring[i]);
            targets.push((c + ring[i]) * 0.5);
            targets.push((ring[i] + ring[(i + 1) % 6]) * 0.5);
            targets.push((c + ring[i] + ring[(i + 1) % 6]) / 3.0);
        }
        let (mut compared, mut hits, mut packets) = (0u32, 0u32, 0u32);
        for round in 0..4000 {
            let o = Vec3A::new(rnd(), rnd(), rnd() - 3.0) * if round % 2 == 0 { 1.0 } else { 8.0 };
            // Exact grid points; points on the edges at random (where the exact edge function
            // is tiny and its f32 computation often exactly zero); anywhere near the fan.
            let on_edge: [Vec3A; 8] = std::array::from_fn(|_| {
                let i = (rnd().abs() * 6.0) as usize % 6;
                let (p, q) = if rnd() < 0.0 {
                    (c, ring[i])
                } else {
                    (ring[i], ring[(i + 1) % 6])
                };
                p + (q - p) * rnd().abs()
            });
            let rays: [ShearedRay; 8] = std::array::from_fn(|k| {
                let t = if round % 3 == 0 {
                    targets[(round + k) % targets.len()]
                } else if round % 3 == 1 {
                    on_edge[k]
                } else {
                    c + Vec3A::new(rnd(), rnd(), rnd() * 0.5) * 1.2
                };
                ShearedRay::new(o, t - o)
            });
            let Some(packet) = ShearedPacket::new(&rays) else {
                continue;
            };
            packets += 1;
            let tmin: [f32; 8] = std::array::from_fn(|k| if k % 4 == 3 { 0.999 } else { 0.0 });
            for v in &tris {
                // Extents around the lanes' own hits: open at t, just past it, unbounded.
                let single: [Option<TriHit>; 8] =
                    std::array::from_fn(|k| rays[k].intersect(tmin[k], f32::INFINITY, v));
                for mode in 0..3 {
                    let tmax: [f32; 8] = std::array::from_fn(|k| match (mode, single[k]) {
                        (1, Some((t, ..))) => t,
                        (2, Some((t, ..))) => f32::from_bits(t.to_bits() + 1),
                        _ => f32::INFINITY,
                    });
                    // Every lane, or a few: a lane outside the mask is not compared.
                    let lanes = if round % 5 == 4 {
                        (round * 37 % 255 + 1) as u8
                    } else {
                        0xff
                    };
                    let got = packet.intersect(lanes, &tmin, &tmax, v);
                    for k in (0..8).filter(|k| lanes & (1 << k) != 0) {
                        let want = rays[k].intersect(tmin[k], tmax[k], v);
                        let lane = (got.hit & (1 << k) != 0)
                            .then(|| (got.t[k], [got.b1[k], got.b2[k]], got.front & (1 << k) != 0));
                        let bits = |h: Option<TriHit>| {
                            h.map(|(t, b, f)| (t.to_bits(), b.map(f32::to_bits), f))
                        };
                        assert_eq!(
                            bits(lane),
                            bits(want),
                            "lane {k}, triangle {v:?}, round {round}, mode {mode}"
                        );
                        compared += 1;
                        hits += want.is_some() as u32;
                    }
                }
            }
        }
        assert!(packets > 3000, "{packets} packets shared their shear axes");
        assert!(hits > compared / 20, "{hits} hits of {compared}");
    }
}
