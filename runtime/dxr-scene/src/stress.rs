//! Closed meshes built in code and rays aimed at their hardest places, with the number of
//! crossings each ray must report: the stress suite's scenes (tests at CI size, `dxr-bench
//! accuracy` at 10^7 rays).
//!
//! Every mesh is closed and wound so that its geometric normal `(v1 − v0) × (v2 − v0)` points
//! out: a ray entering the solid sees a front face, one leaving it a back face. Along a ray
//! that starts outside, entries equal exits; from inside there is one exit more.

use crate::{Blas, BlasGeometry, Geometry, RayInput, TriangleBlas, TriangleMesh};
use glam::{DVec3, Vec3A};

/// A small deterministic generator (xorshift64*), so suites are reproducible without a crate.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed (any value).
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A uniform direction on the unit sphere.
    pub fn direction(&mut self) -> DVec3 {
        let z = 2.0 * self.unit() - 1.0;
        let a = std::f64::consts::TAU * self.unit();
        let r = (1.0 - z * z).max(0.0).sqrt();
        DVec3::new(r * a.cos(), r * a.sin(), z)
    }
}

fn orient_outward(mut mesh: TriangleMesh) -> TriangleMesh {
    let p = |i: u32| DVec3::from(mesh.positions[i as usize].map(f64::from));
    let vol: f64 = mesh
        .indices
        .iter()
        .map(|t| p(t[0]).dot(p(t[1]).cross(p(t[2]))))
        .sum();
    if vol < 0.0 {
        for t in &mut mesh.indices {
            t.swap(1, 2);
        }
    }
    mesh
}

/// The surface of the cube `center ± half`, each face an `n × n` grid of quads split along a
/// diagonal. With `half` and `center` on a coarse binary grid every vertex is exact, so the mesh
/// is exactly convex.
pub fn cube_grid(n: u32, half: f32, center: [f32; 3]) -> TriangleMesh {
    let mut positions = Vec::new();
    let mut indices = Vec::new();
    for axis in 0..3 {
        for side in [-1.0f32, 1.0] {
            let base = positions.len() as u32;
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            for j in 0..=n {
                for i in 0..=n {
                    let mut p = [0.0f32; 3];
                    p[axis] = center[axis] + side * half;
                    p[u] = center[u] - half + 2.0 * half * i as f32 / n as f32;
                    p[v] = center[v] - half + 2.0 * half * j as f32 / n as f32;
                    positions.push(p);
                }
            }
            let at = |i: u32, j: u32| base + j * (n + 1) + i;
            for j in 0..n {
                for i in 0..n {
                    let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                    // Alternate the diagonal so both orientations of shared edges occur.
                    let (t0, t1) = if (i + j) % 2 == 0 {
                        ([a, b, c], [a, c, d])
                    } else {
                        ([a, b, d], [b, c, d])
                    };
                    // The same (u, v) winding faces +axis on both sides: flip the −axis side.
                    for t in [t0, t1] {
                        indices.push(if side < 0.0 { [t[0], t[2], t[1]] } else { t });
                    }
                }
            }
        }
    }
    // Faces meet along the cube's edges with duplicated vertices at equal positions; merge them
    // so the mesh is closed by index as well as by position.
    let mut remap = Vec::with_capacity(positions.len());
    let mut unique: Vec<[f32; 3]> = Vec::new();
    let mut seen = std::collections::HashMap::new();
    for p in &positions {
        let key = p.map(f32::to_bits);
        let id = *seen.entry(key).or_insert_with(|| {
            unique.push(*p);
            unique.len() as u32 - 1
        });
        remap.push(id);
    }
    for t in &mut indices {
        *t = t.map(|i| remap[i as usize]);
    }
    orient_outward(TriangleMesh {
        positions: unique,
        indices,
    })
}

/// A geodesic sphere: an icosahedron subdivided `level` times, vertices pushed to the sphere
/// (then rounded to f32, so it is convex only up to rounding).
pub fn icosphere(level: u32, radius: f32, center: [f32; 3]) -> TriangleMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut verts: Vec<DVec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| DVec3::new(x, y, z).normalize())
    .collect();
    let mut faces: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..level {
        let mut mid = std::collections::HashMap::new();
        let mut next = Vec::with_capacity(faces.len() * 4);
        let mut midpoint = |a: u32, b: u32, verts: &mut Vec<DVec3>| -> u32 {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                verts.push(((verts[a as usize] + verts[b as usize]) * 0.5).normalize());
                verts.len() as u32 - 1
            })
        };
        for [a, b, c] in faces {
            let ab = midpoint(a, b, &mut verts);
            let bc = midpoint(b, c, &mut verts);
            let ca = midpoint(c, a, &mut verts);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        faces = next;
    }
    let c = DVec3::from(center.map(f64::from));
    orient_outward(TriangleMesh {
        positions: verts
            .iter()
            .map(|v| (c + *v * radius as f64).as_vec3().to_array())
            .collect(),
        indices: faces,
    })
}

/// A bottom-level structure of `mesh` as one opaque triangle geometry.
pub fn opaque_blas(mesh: &TriangleMesh) -> std::sync::Arc<Blas> {
    std::sync::Arc::new(Blas {
        geometries: vec![BlasGeometry {
            geometry: Geometry::Triangles(TriangleBlas::build(mesh).expect("the mesh builds")),
            opaque: true,
            no_duplicate_anyhit: false,
            omm: None,
        }],
    })
}

/// An instance of `blas` with `transform` and `mask`, its ID, contribution and flags 0.
pub fn instance(
    transform: [[f32; 4]; 3],
    mask: u32,
    blas: &std::sync::Arc<Blas>,
) -> crate::Instance {
    crate::Instance {
        transform,
        id: 0,
        mask,
        contribution: 0,
        flags: 0,
        blas: Some(blas.clone()),
    }
}

/// A torus around the z axis (`major` to the tube's centre, `minor` the tube radius), `nu × nv`
/// quads: closed and not convex.
pub fn torus(major: f32, minor: f32, nu: u32, nv: u32, center: [f32; 3]) -> TriangleMesh {
    let mut positions = Vec::new();
    let mut indices = Vec::new();
    let c = DVec3::from(center.map(f64::from));
    for j in 0..nv {
        for i in 0..nu {
            let a = std::f64::consts::TAU * i as f64 / nu as f64;
            let b = std::f64::consts::TAU * j as f64 / nv as f64;
            let r = major as f64 + minor as f64 * b.cos();
            let p = c + DVec3::new(r * a.cos(), r * a.sin(), minor as f64 * b.sin());
            positions.push(p.as_vec3().to_array());
        }
    }
    let at = |i: u32, j: u32| (j % nv) * nu + (i % nu);
    for j in 0..nv {
        for i in 0..nu {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            indices.push([a, b, c]);
            indices.push([a, c, d]);
        }
    }
    orient_outward(TriangleMesh { positions, indices })
}

/// Front (entering) and back (leaving) crossings along a ray.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Crossings {
    /// Front-face hits.
    pub front: u32,
    /// Back-face hits.
    pub back: u32,
}

/// Every hit within `[tmin, tmax]` (the extent never shrinks), through the structure's BVH
/// traversal and triangle test.
pub fn crossings(blas: &TriangleBlas, ray: &RayInput) -> Crossings {
    let mut c = Crossings::default();
    blas.candidates(ray, &mut |_, (_, _, front)| {
        if front {
            c.front += 1;
        } else {
            c.back += 1;
        }
        Some(ray.tmax)
    });
    c
}

/// What a hard ray must report.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Expect {
    /// Exactly these crossings.
    Exactly(Crossings),
    /// Either nothing or one entry and one exit (a ray whose rounding may take it past the
    /// solid, e.g. through a convex mesh's outer edge).
    NoneOrThrough,
    /// Entries and exits balance (`back − front` = 1 from inside, 0 from outside).
    Balanced {
        /// Whether the origin is inside the solid.
        inside: bool,
    },
}

/// A ray and its expectation.
#[derive(Clone, Copy, Debug)]
pub struct HardRay {
    /// The ray.
    pub ray: RayInput,
    /// The vertex or edge point it was aimed at.
    pub target: [f32; 3],
    /// What it must report.
    pub expect: Expect,
}

/// Leak and double-hit counts over many rays.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    /// Rays checked.
    pub rays: u64,
    /// Crossings missing against the expectation.
    pub leaks: u64,
    /// Crossings reported more often than expected.
    pub doubles: u64,
    /// Balanced-expectation rays that did not balance.
    pub unbalanced: u64,
}

impl Tally {
    /// Checks one ray's crossings against its expectation.
    pub fn add(&mut self, got: Crossings, expect: Expect) {
        self.rays += 1;
        let diff = |got: u32, want: u32| (want.saturating_sub(got), got.saturating_sub(want));
        match expect {
            Expect::Exactly(w) => {
                let (lf, df) = diff(got.front, w.front);
                let (lb, db) = diff(got.back, w.back);
                self.leaks += (lf + lb) as u64;
                self.doubles += (df + db) as u64;
            }
            Expect::NoneOrThrough => {
                if got != Crossings::default() {
                    let (lf, df) = diff(got.front, 1);
                    let (lb, db) = diff(got.back, 1);
                    self.leaks += (lf + lb) as u64;
                    self.doubles += (df + db) as u64;
                }
            }
            Expect::Balanced { inside } => {
                if got.back as i64 - got.front as i64 != inside as i64 {
                    self.unbalanced += 1;
                }
            }
        }
    }

    /// Whether nothing went wrong.
    pub fn clean(&self) -> bool {
        self.leaks == 0 && self.doubles == 0 && self.unbalanced == 0
    }

    /// Adds another tally.
    pub fn merge(&mut self, o: Tally) {
        self.rays += o.rays;
        self.leaks += o.leaks;
        self.doubles += o.doubles;
        self.unbalanced += o.unbalanced;
    }
}

fn f32v(v: DVec3) -> Vec3A {
    Vec3A::from(v.as_vec3())
}

fn ray(o: Vec3A, d: Vec3A) -> RayInput {
    RayInput {
        origin: o.to_array(),
        direction: d.to_array(),
        tmin: 0.0,
        tmax: f32::INFINITY,
    }
}

/// Rays into a [`cube_grid`] (same `n`, `half`, `center`) aimed exactly at vertices and edge
/// points of the face grids (vertices, edge midpoints, diagonal midpoints), from outside at
/// random slants and from inside; `scale` multiplies every direction (a power of two keeps the
/// ray's line). Targets inside a face have exact expectations; targets on the cube's own edges
/// may be passed by rounding ([`Expect::NoneOrThrough`]).
pub fn cube_rays(
    n: u32,
    half: f32,
    center: [f32; 3],
    count: usize,
    scale: f32,
    rng: &mut Rng,
) -> Vec<HardRay> {
    let c = DVec3::from(center.map(f64::from));
    let h = half as f64;
    let mut out = Vec::with_capacity(count);
    while out.len() < count {
        let axis = (rng.next_u64() % 3) as usize;
        let side = if rng.next_u64() & 1 == 0 { -1.0 } else { 1.0 };
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        // Half-steps: vertices (even, even), edge midpoints and cell centres (a diagonal).
        let (iu, iv) = (
            rng.next_u64() % (2 * n as u64 + 1),
            rng.next_u64() % (2 * n as u64 + 1),
        );
        let mut t = DVec3::ZERO;
        t[axis] = c[axis] + side * h;
        t[u] = c[u] - h + h * iu as f64 / n as f64;
        t[v] = c[v] - h + h * iv as f64 / n as f64;
        let target = f32v(t);
        let on_cube_edge = iu == 0 || iv == 0 || iu == 2 * n as u64 || iv == 2 * n as u64;
        let inside = rng.next_u64().is_multiple_of(4);
        let origin = if inside {
            f32v(c + DVec3::new(rng.unit() - 0.5, rng.unit() - 0.5, rng.unit() - 0.5) * h)
        } else {
            // Outside the face's plane, anywhere in the half-space at a distance of 1–5 sizes.
            let mut d = rng.direction();
            d[axis] = side * d[axis].abs().max(0.05);
            f32v(t + d.normalize() * h * (1.0 + 4.0 * rng.unit()))
        };
        let dir = (target - origin) * scale;
        if dir == Vec3A::ZERO || !dir.is_finite() {
            continue;
        }
        // From inside a convex solid every ray leaves it exactly once, whatever it aims at.
        let expect = if inside {
            Expect::Exactly(Crossings { front: 0, back: 1 })
        } else if on_cube_edge {
            Expect::NoneOrThrough
        } else {
            Expect::Exactly(Crossings { front: 1, back: 1 })
        };
        out.push(HardRay {
            ray: ray(origin, dir),
            target: target.to_array(),
            expect,
        });
    }
    out
}

/// Rays aimed at the vertices and edge midpoints of a mesh, from outside (where the target
/// faces the origin at a fair angle, so rounding cannot carry the ray past a convex solid) and
/// from inside (`inside_radius` around `center`). Only for convex meshes.
pub fn convex_vertex_rays(
    mesh: &TriangleMesh,
    center: [f32; 3],
    inside_radius: f32,
    count: usize,
    rng: &mut Rng,
) -> Vec<HardRay> {
    let c = DVec3::from(center.map(f64::from));
    let p = |i: u32| Vec3A::from_array(mesh.positions[i as usize]);
    let mut out = Vec::with_capacity(count);
    while out.len() < count {
        let tri = mesh.indices[(rng.next_u64() % mesh.indices.len() as u64) as usize];
        let k = (rng.next_u64() % 3) as usize;
        let target = if rng.next_u64() & 1 == 0 {
            p(tri[k])
        } else {
            (p(tri[k]) + p(tri[(k + 1) % 3])) * 0.5
        };
        let tn = (target.as_dvec3() - c).normalize();
        let inside = rng.next_u64().is_multiple_of(4);
        let origin = if inside {
            f32v(c + rng.direction() * inside_radius as f64 * rng.unit())
        } else {
            let mut d = rng.direction();
            if d.dot(tn) < 0.3 {
                d = (d + tn * 1.5).normalize();
            }
            if d.dot(tn) < 0.3 {
                continue;
            }
            let r = (target.as_dvec3() - c).length();
            f32v(target.as_dvec3() + d * r * (0.5 + 3.0 * rng.unit()))
        };
        let dir = target - origin;
        if dir == Vec3A::ZERO {
            continue;
        }
        let expect = Expect::Exactly(if inside {
            Crossings { front: 0, back: 1 }
        } else {
            Crossings { front: 1, back: 1 }
        });
        out.push(HardRay {
            ray: ray(origin, dir),
            target: target.to_array(),
            expect,
        });
    }
    out
}

/// Rays aimed at the vertices of any closed mesh from random points of a sphere around it
/// (`radius` from `center`); the check is that entries and exits balance.
pub fn closed_vertex_rays(
    mesh: &TriangleMesh,
    center: [f32; 3],
    radius: f32,
    count: usize,
    rng: &mut Rng,
) -> Vec<HardRay> {
    let c = DVec3::from(center.map(f64::from));
    (0..count)
        .filter_map(|_| {
            let i = (rng.next_u64() % mesh.positions.len() as u64) as usize;
            let target = Vec3A::from_array(mesh.positions[i]);
            let origin = f32v(c + rng.direction() * radius as f64);
            let dir = target - origin;
            (dir != Vec3A::ZERO).then(|| HardRay {
                ray: ray(origin, dir),
                target: target.to_array(),
                expect: Expect::Balanced { inside: false },
            })
        })
        .collect()
}

/// Rays grazing the `+axis` face of a [`cube_grid`] at `angle` radians from its plane, aimed at
/// grid points inside the face from beyond the cube's side: one entry through that face, one
/// exit. The origin is far enough that its height above the plane survives rounding.
pub fn grazing_rays(
    n: u32,
    half: f32,
    center: [f32; 3],
    angle: f64,
    count: usize,
    rng: &mut Rng,
) -> Vec<HardRay> {
    let c = DVec3::from(center.map(f64::from));
    let h = half as f64;
    let ulp = (c.abs().max_element() + h) * f32::EPSILON as f64;
    let dist = (4.0 * h).max(8.0 * ulp / angle.sin());
    let mut out = Vec::with_capacity(count);
    while out.len() < count {
        let (iu, iv) = (
            1 + rng.next_u64() % (2 * n as u64 - 1),
            1 + rng.next_u64() % (2 * n as u64 - 1),
        );
        // The +z face: u = x, v = y.
        let t = c + DVec3::new(
            -h + h * iu as f64 / n as f64,
            -h + h * iv as f64 / n as f64,
            h,
        );
        let a = std::f64::consts::TAU * rng.unit();
        let back = DVec3::new(a.cos() * angle.cos(), a.sin() * angle.cos(), angle.sin());
        let origin = f32v(t + back * dist);
        let target = f32v(t);
        if origin.z <= target.z {
            continue;
        }
        out.push(HardRay {
            ray: ray(origin, target - origin),
            target: target.to_array(),
            expect: Expect::Exactly(Crossings { front: 1, back: 1 }),
        });
    }
    out
}
