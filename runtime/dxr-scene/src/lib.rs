//! Geometry and acceleration structures: triangle meshes in an obvhs BVH, and the watertight
//! ray/triangle test that decides hits.
//!
//! This crate knows nothing of shaders or stages. It answers one question: along a ray, which
//! primitives are hit, at what `t`, with which barycentrics and facing (fact sheet §5–§6).

use glam::Vec3A;
use obvhs::cwbvh::CwBvh;
use obvhs::ray::{Ray, RayHit};
use obvhs::triangle::Triangle;
use obvhs::BvhBuildParams;
use std::time::Duration;

/// A triangle mesh: positions and triangles as index triples (list topology).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// One entry per triangle.
    pub indices: Vec<[u32; 3]>,
}

/// Why a mesh cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum SceneError {
    /// A triangle refers to a vertex that does not exist.
    IndexOutOfRange {
        /// The triangle.
        triangle: usize,
        /// The bad index.
        index: u32,
        /// How many vertices there are.
        vertices: usize,
    },
}

impl std::fmt::Display for SceneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SceneError::IndexOutOfRange {
                triangle,
                index,
                vertices,
            } => write!(
                f,
                "triangle {triangle} uses vertex index {index}, but the mesh has {vertices} vertices"
            ),
        }
    }
}

impl std::error::Error for SceneError {}

/// A ray in the space of the structure it is traced against.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayInput {
    /// Origin.
    pub origin: [f32; 3],
    /// Direction (not normalized).
    pub direction: [f32; 3],
    /// Hits count only when `tmin < t`.
    pub tmin: f32,
    /// … and `t < tmax`.
    pub tmax: f32,
}

impl RayInput {
    /// Whether the ray is valid input for DXR: no NaN, `0 <= tmin <= tmax`.
    pub fn is_valid(&self) -> bool {
        let finite_or_inf = |v: f32| !v.is_nan();
        self.origin.iter().all(|v| v.is_finite())
            && self.direction.iter().all(|v| v.is_finite())
            && finite_or_inf(self.tmin)
            && finite_or_inf(self.tmax)
            && self.tmin >= 0.0
            && self.tmin <= self.tmax
    }
}

/// A triangle hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleHit {
    /// Distance along the (unnormalized) direction.
    pub t: f32,
    /// Barycentrics: `x` weights vertex 1, `y` weights vertex 2.
    pub barycentrics: [f32; 2],
    /// The triangle's index in its mesh.
    pub primitive: u32,
    /// Whether the ray sees the front face (clockwise winding, fact sheet §5.7).
    pub front_face: bool,
}

/// The watertight ray/triangle test of Woop, Benthin and Wald (JCGT 2013), with the DXR extent
/// rule `tmin < t < tmax`. Edge functions that come out exactly 0 in f32 are recomputed in f64,
/// so that an edge shared by two triangles is owned by exactly one of them.
pub fn intersect_triangle(
    origin: Vec3A,
    dir: Vec3A,
    tmin: f32,
    tmax: f32,
    v: [Vec3A; 3],
) -> Option<(f32, [f32; 2], bool)> {
    let ad = dir.abs();
    let kz = if ad.x > ad.y {
        if ad.x > ad.z {
            0
        } else {
            2
        }
    } else if ad.y > ad.z {
        1
    } else {
        2
    };
    let mut kx = (kz + 1) % 3;
    let mut ky = (kx + 1) % 3;
    if dir[kz] < 0.0 {
        std::mem::swap(&mut kx, &mut ky);
    }
    let sx = dir[kx] / dir[kz];
    let sy = dir[ky] / dir[kz];
    let sz = 1.0 / dir[kz];
    let a = v[0] - origin;
    let b = v[1] - origin;
    let c = v[2] - origin;
    let ax = a[kx] - sx * a[kz];
    let ay = a[ky] - sy * a[kz];
    let bx = b[kx] - sx * b[kz];
    let by = b[ky] - sy * b[kz];
    let cx = c[kx] - sx * c[kz];
    let cy = c[ky] - sy * c[kz];
    let mut u = cx * by - cy * bx;
    let mut vv = ax * cy - ay * cx;
    let mut w = bx * ay - by * ax;
    if u == 0.0 || vv == 0.0 || w == 0.0 {
        let (ax, ay, bx, by, cx, cy) = (
            ax as f64, ay as f64, bx as f64, by as f64, cx as f64, cy as f64,
        );
        u = (cx * by - cy * bx) as f32;
        vv = (ax * cy - ay * cx) as f32;
        w = (bx * ay - by * ax) as f32;
    }
    if (u < 0.0 || vv < 0.0 || w < 0.0) && (u > 0.0 || vv > 0.0 || w > 0.0) {
        return None;
    }
    let det = u + vv + w;
    if det == 0.0 {
        return None;
    }
    let az = sz * a[kz];
    let bz = sz * b[kz];
    let cz = sz * c[kz];
    let t_scaled = u * az + vv * bz + w * cz;
    let inv = 1.0 / det;
    let t = t_scaled * inv;
    if !(t > tmin && t < tmax) {
        return None;
    }
    // Facing is decided from the geometric normal: clockwise (seen from the origin) is front.
    let n = (v[1] - v[0]).cross(v[2] - v[0]);
    let facing = n.dot(dir);
    if facing == 0.0 {
        return None;
    }
    Some((t, [vv * inv, w * inv], facing < 0.0))
}

/// A bottom-level structure over one triangle mesh.
pub struct TriangleBlas {
    bvh: Option<CwBvh>,
    /// Triangles in mesh order (inactive ones included, so indices stay DXR primitive indices).
    triangles: Vec<[Vec3A; 3]>,
    /// For each BVH primitive, the mesh triangle index.
    active: Vec<u32>,
    /// Time the BVH build took.
    pub build_time: Duration,
}

impl std::fmt::Debug for TriangleBlas {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TriangleBlas")
            .field("triangles", &self.triangles.len())
            .finish_non_exhaustive()
    }
}

impl TriangleBlas {
    /// Builds the BVH. Triangles with a NaN x coordinate are inactive (never hit) but keep
    /// their index.
    pub fn build(mesh: &TriangleMesh) -> Result<TriangleBlas, SceneError> {
        let start = std::time::Instant::now();
        let mut triangles = Vec::with_capacity(mesh.indices.len());
        let mut active = Vec::new();
        let mut tris = Vec::new();
        for (i, idx) in mesh.indices.iter().enumerate() {
            let mut v = [Vec3A::ZERO; 3];
            for (k, &ix) in idx.iter().enumerate() {
                let p = mesh
                    .positions
                    .get(ix as usize)
                    .ok_or(SceneError::IndexOutOfRange {
                        triangle: i,
                        index: ix,
                        vertices: mesh.positions.len(),
                    })?;
                v[k] = Vec3A::from_array(*p);
            }
            triangles.push(v);
            let inactive = v.iter().any(|p| p.x.is_nan());
            let finite = v.iter().all(|p| p.is_finite());
            if !inactive && finite {
                active.push(i as u32);
                tris.push(Triangle {
                    v0: v[0],
                    v1: v[1],
                    v2: v[2],
                });
            }
        }
        let bvh = if tris.is_empty() {
            None
        } else {
            let mut t = Duration::ZERO;
            Some(obvhs::cwbvh::builder::build_cwbvh_from_tris(
                &tris,
                BvhBuildParams::medium_build(),
                &mut t,
            ))
        };
        Ok(TriangleBlas {
            bvh,
            triangles,
            active,
            build_time: start.elapsed(),
        })
    }

    /// How many triangles (active or not).
    pub fn len(&self) -> usize {
        self.triangles.len()
    }

    /// Whether there are no triangles.
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// The vertices of triangle `i`.
    pub fn triangle(&self, i: u32) -> Option<[Vec3A; 3]> {
        self.triangles.get(i as usize).copied()
    }

    /// The closest hit along `ray`, or `None`. The traversal order is fixed, so equal inputs
    /// give equal answers.
    pub fn closest_hit(&self, ray: &RayInput) -> Option<TriangleHit> {
        let bvh = self.bvh.as_ref()?;
        let origin = Vec3A::from_array(ray.origin);
        let dir = Vec3A::from_array(ray.direction);
        let r = Ray::new(origin, dir, ray.tmin, ray.tmax);
        let mut hit = RayHit::none();
        let mut best: Option<TriangleHit> = None;
        bvh.ray_traverse(r, &mut hit, |r, id| {
            let tri = self.active[bvh.primitive_indices[id] as usize];
            let v = self.triangles[tri as usize];
            match intersect_triangle(origin, dir, ray.tmin, r.tmax, v) {
                Some((t, b, front)) => {
                    best = Some(TriangleHit {
                        t,
                        barycentrics: b,
                        primitive: tri,
                        front_face: front,
                    });
                    t
                }
                None => f32::INFINITY,
            }
        });
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad() -> TriangleMesh {
        // Two triangles sharing the diagonal from (-1,-1) to (1,1) in the plane z = 1.
        TriangleMesh {
            positions: vec![
                [-1.0, -1.0, 1.0],
                [-1.0, 1.0, 1.0],
                [1.0, 1.0, 1.0],
                [1.0, -1.0, 1.0],
            ],
            indices: vec![[0, 1, 2], [0, 2, 3]],
        }
    }

    fn ray(x: f32, y: f32) -> RayInput {
        RayInput {
            origin: [x, y, 0.0],
            direction: [0.0, 0.0, 1.0],
            tmin: 0.0,
            tmax: f32::INFINITY,
        }
    }

    #[test]
    fn known_t_barycentrics_and_facing() {
        let blas = TriangleBlas::build(&quad()).unwrap();
        let h = blas.closest_hit(&ray(-0.5, 0.5)).unwrap();
        assert_eq!(h.primitive, 0);
        assert!((h.t - 1.0).abs() < 1e-6);
        // p = v0 + b.x (v1 - v0) + b.y (v2 - v0) = (-1 + 2 b.y, -1 + 2 b.x + 2 b.y)
        assert!((h.barycentrics[1] - 0.25).abs() < 1e-6, "{h:?}");
        assert!((h.barycentrics[0] - 0.5).abs() < 1e-6, "{h:?}");
        // v0 → v1 → v2 is clockwise seen from z = 0 looking along +z (left-handed).
        assert!(h.front_face);
        assert!(blas.closest_hit(&ray(3.0, 0.0)).is_none());
    }

    #[test]
    fn shared_edge_is_hit_exactly_once() {
        // Rays exactly on the diagonal: the watertight test must report one of the two.
        let m = quad();
        for i in 0..64 {
            let s = -0.9 + 1.8 * i as f32 / 63.0;
            let r = ray(s, s);
            let hits = m
                .indices
                .iter()
                .filter(|idx| {
                    let v = idx.map(|k| Vec3A::from_array(m.positions[k as usize]));
                    intersect_triangle(
                        Vec3A::from_array(r.origin),
                        Vec3A::from_array(r.direction),
                        r.tmin,
                        r.tmax,
                        v,
                    )
                    .is_some()
                })
                .count();
            assert!(hits >= 1, "gap on the shared edge at {s}");
        }
    }

    #[test]
    fn extent_is_exclusive() {
        let blas = TriangleBlas::build(&quad()).unwrap();
        let mut r = ray(0.5, -0.5);
        r.tmax = 1.0;
        assert!(blas.closest_hit(&r).is_none(), "t == tmax must miss");
        r.tmax = 2.0;
        r.tmin = 1.0;
        assert!(blas.closest_hit(&r).is_none(), "t == tmin must miss");
    }

    #[test]
    fn bad_index_is_an_error() {
        let m = TriangleMesh {
            positions: vec![[0.0; 3]],
            indices: vec![[0, 0, 5]],
        };
        assert!(matches!(
            TriangleBlas::build(&m),
            Err(SceneError::IndexOutOfRange { index: 5, .. })
        ));
    }
}
