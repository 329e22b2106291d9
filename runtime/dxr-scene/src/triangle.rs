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
