//! Geometry and acceleration structures: triangle meshes in an obvhs BVH, and the watertight
//! ray/triangle test that decides hits.
//!
//! This crate knows nothing of shaders or stages. It answers one question: along a ray, which
//! primitives are hit, at what `t`, with which barycentrics and facing (fact sheet §5–§6).

mod convert;
mod omm;
mod prefetch;
pub mod stress;
mod traverse;
mod triangle;

pub use omm::{
    micro_triangle_index, omm_special_index, omm_state, GeometryOmm, OmmFormat, OpacityMicromap,
    MAX_SUBDIVISION_LEVEL,
};
use traverse::Count;
pub use traverse::{BoxRay, WalkCounter};

pub use triangle::{intersect_triangle, is_degenerate, ShearedRay, TriHit, TriangleTest};

use glam::Vec3A;
use obvhs::cwbvh::CwBvh;
use obvhs::triangle::Triangle;
use obvhs::BvhBuildParams;
use std::time::Duration;

/// A [`Count`] that also picks the compiled triangle walk: the shared uncounted one
/// ([`TriangleBlas::candidates`]) or the counting one.
trait Walks: Count {
    fn triangles(
        &self,
        blas: &TriangleBlas,
        ray: &RayInput,
        visit: &mut dyn FnMut(u32, TriHit) -> Option<f32>,
    );
}

impl Walks for () {
    #[inline(always)]
    fn triangles(
        &self,
        blas: &TriangleBlas,
        ray: &RayInput,
        visit: &mut dyn FnMut(u32, TriHit) -> Option<f32>,
    ) {
        blas.candidates(ray, visit)
    }
}

impl Walks for WalkCounter {
    #[inline(always)]
    fn triangles(
        &self,
        blas: &TriangleBlas,
        ray: &RayInput,
        visit: &mut dyn FnMut(u32, TriHit) -> Option<f32>,
    ) {
        blas.candidates_counted(ray, self, visit)
    }
}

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
    /// A triangle or box has a coordinate beyond [`MAX_COORDINATE`]: the BVH builder's surface
    /// areas would overflow `f32`.
    CoordinateOutOfRange {
        /// `"triangle"` or `"box"`.
        what: &'static str,
        /// Its index in the geometry.
        index: usize,
        /// The coordinate.
        value: f32,
    },
}

/// The largest coordinate magnitude a geometry may have (2^62 ≈ 4.6e18): the squared extent
/// of a BVH node, which the builder's surface-area heuristic computes in `f32`, stays finite.
pub const MAX_COORDINATE: f32 = 4_611_686_018_427_387_904.0;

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
            SceneError::CoordinateOutOfRange { what, index, value } => write!(
                f,
                "{what} {index} has the coordinate {value:e}, beyond ±{MAX_COORDINATE:e} (2^62): BVH bounds that large overflow f32; scale the geometry or move it into an instance transform"
            ),
        }
    }
}

impl std::error::Error for SceneError {}

/// A ray in the space of the structure it is traced against. Laid out as HLSL's `RayDesc`
/// (origin, tmin, direction, tmax), which generated code writes in those pieces: a copy
/// between the two then moves each piece from where it was stored (a load across two stores
/// is not forwarded from the store buffer and waits until both have reached the cache).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct RayInput {
    /// Origin.
    pub origin: [f32; 3],
    /// Hits count only when `tmin < t`.
    pub tmin: f32,
    /// Direction (not normalized).
    pub direction: [f32; 3],
    /// … and `t < tmax`.
    pub tmax: f32,
}

impl RayInput {
    /// Whether the ray is valid input for DXR: no NaN, `0 <= tmin <= tmax`.
    #[inline]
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

/// A triangle hit. Laid out with the barycentrics first, so that in an [`InstanceHit`] they
/// share its first 16 bytes with the indices: copies of a hit move it as 16 + 8 + … bytes, and
/// an 8-byte load of the barycentrics across two of those stores is not forwarded from the
/// store buffer (it waits until both reach the cache).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct TriangleHit {
    /// Barycentrics: `x` weights vertex 1, `y` weights vertex 2.
    pub barycentrics: [f32; 2],
    /// Distance along the (unnormalized) direction.
    pub t: f32,
    /// The triangle's index in its mesh.
    pub primitive: u32,
    /// Whether the ray sees the front face (clockwise winding, fact sheet §5.7).
    pub front_face: bool,
}

/// A bottom-level structure over one triangle mesh.
pub struct TriangleBlas {
    bvh: Option<CwBvh>,
    test: TriangleTest,
    /// Triangles in mesh order (inactive ones included, so indices stay DXR primitive indices).
    triangles: Vec<[Vec3A; 3]>,
    /// For each BVH leaf slot (`primitive_indices` position), the mesh triangle index and its
    /// vertices: the walk reads triangles in leaf order from one array.
    leaf_index: Vec<u32>,
    leaf_triangles: Vec<[Vec3A; 3]>,
    /// Triangles with a NaN or infinite coordinate (inactive), and degenerate ones.
    nonfinite: u32,
    degenerate: u32,
    /// Time the BVH build took.
    pub build_time: Duration,
    /// Where that time went.
    pub phases: BuildPhases,
}

/// The stages of a triangle BVH build and the time each took (summed over the structures of
/// a scene by [`Tlas::build_phases`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BuildPhases {
    /// Checking and classifying the triangles (non-finite, degenerate, active) and copying
    /// the active ones for the builder.
    pub prepare: Duration,
    /// obvhs's PLOC: the binary tree.
    pub ploc: Duration,
    /// obvhs's reinsertion optimizer on the binary tree.
    pub reinsertion: Duration,
    /// The binary tree → CWBVH conversion (the cost table and the wide nodes).
    pub wide: Duration,
    /// The triangles copied in leaf order for the walk.
    pub leaves: Duration,
}

impl std::ops::AddAssign for BuildPhases {
    fn add_assign(&mut self, o: BuildPhases) {
        self.prepare += o.prepare;
        self.ploc += o.ploc;
        self.reinsertion += o.reinsertion;
        self.wide += o.wide;
        self.leaves += o.leaves;
    }
}

impl std::fmt::Debug for TriangleBlas {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TriangleBlas")
            .field("triangles", &self.triangles.len())
            .finish_non_exhaustive()
    }
}

/// Triangles per task in the parallel passes of a triangle build: small meshes stay on one
/// thread, where a task costs more than it saves.
const PREP_CHUNK: usize = 1 << 14;

/// What [`prepare`] found a triangle to be.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Prep {
    /// In the BVH.
    Active,
    /// A NaN x coordinate (inactive by the fact sheet's rule) or a non-finite one: never hit.
    Inactive,
    /// Collinear vertices: never hit.
    Degenerate,
    /// An index or coordinate out of range (the build fails).
    Invalid,
}

/// Triangle `i`'s vertices and what it is, or why the mesh is invalid.
fn prepare(mesh: &TriangleMesh, i: usize) -> Result<([Vec3A; 3], Prep), SceneError> {
    let idx = mesh.indices[i];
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
    let inactive = v.iter().any(|p| p.x.is_nan());
    if let Some(value) = v
        .iter()
        .flat_map(|p| p.to_array())
        .find(|c| c.is_finite() && c.abs() > MAX_COORDINATE)
        .filter(|_| !inactive)
    {
        return Err(SceneError::CoordinateOutOfRange {
            what: "triangle",
            index: i,
            value,
        });
    }
    let prep = if inactive || !v.iter().all(|p| p.is_finite()) {
        Prep::Inactive
    } else if is_degenerate(&v) {
        Prep::Degenerate
    } else {
        Prep::Active
    };
    Ok((v, prep))
}

impl TriangleBlas {
    /// Builds the BVH with the default options. Triangles with a NaN x coordinate are inactive
    /// (never hit) but keep their index; so are degenerate ones (collinear vertices).
    pub fn build(mesh: &TriangleMesh) -> Result<TriangleBlas, SceneError> {
        TriangleBlas::build_with(mesh, &BuildOptions::default())
    }

    /// Builds the BVH with `options`.
    pub fn build_with(
        mesh: &TriangleMesh,
        options: &BuildOptions,
    ) -> Result<TriangleBlas, SceneError> {
        use rayon::prelude::*;
        let start = std::time::Instant::now();
        // Each pass runs on the rayon pool in chunks (one chunk, on this thread, for meshes
        // below the chunk size). The classes are in triangle order, so the error names the
        // first invalid triangle whichever chunk finished first.
        let (triangles, classes): (Vec<[Vec3A; 3]>, Vec<Prep>) = (0..mesh.indices.len())
            .into_par_iter()
            .with_min_len(PREP_CHUNK)
            .map(|i| prepare(mesh, i).unwrap_or(([Vec3A::ZERO; 3], Prep::Invalid)))
            .unzip();
        if let Some(first) = classes.iter().position(|&c| c == Prep::Invalid) {
            prepare(mesh, first)?;
        }
        let active: Vec<u32> = (0..classes.len() as u32)
            .filter(|&i| classes[i as usize] == Prep::Active)
            .collect();
        let degenerate = classes.iter().filter(|&&c| c == Prep::Degenerate).count() as u32;
        let nonfinite = (classes.len() - active.len()) as u32 - degenerate;
        let mut tris: Vec<Tri> = active
            .par_iter()
            .with_min_len(PREP_CHUNK)
            .map(|&i| Tri(triangles[i as usize]))
            .collect();
        let mut phases = BuildPhases {
            prepare: start.elapsed(),
            ..BuildPhases::default()
        };
        let bvh = if tris.is_empty() {
            None
        } else {
            Some(convert::build(&tris, options.quality.params(), &mut phases))
        };
        let leaves = std::time::Instant::now();
        let leaf_index: Vec<u32> = bvh.as_ref().map_or(Vec::new(), |b| {
            b.primitive_indices
                .par_iter()
                .with_min_len(PREP_CHUNK)
                .map(|&p| active[p as usize])
                .collect()
        });
        // The leaf-order triangles go where the builder's copy was (one slot per active
        // triangle, and the tree holds each once): on big meshes a fresh array of that size
        // cost a page fault every 4 KiB.
        tris.resize(leaf_index.len(), Tri([Vec3A::ZERO; 3]));
        tris.par_iter_mut()
            .zip(leaf_index.par_iter())
            .with_min_len(PREP_CHUNK)
            .for_each(|(t, &i)| *t = Tri(triangles[i as usize]));
        // In place (same size and alignment).
        let leaf_triangles: Vec<[Vec3A; 3]> = tris.into_iter().map(|t| t.0).collect();
        phases.leaves = leaves.elapsed();
        Ok(TriangleBlas {
            bvh,
            test: options.test,
            triangles,
            leaf_index,
            leaf_triangles,
            nonfinite,
            degenerate,
            build_time: start.elapsed(),
            phases,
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
        self.hit(ray, false)
    }

    /// [`TriangleBlas::closest_hit`] of up to 8 rays at once: where the CPU has AVX2 and the
    /// rays share an octant, one packet walk (`traverse::traverse_packet8`: each ray visits
    /// what its own walk would, in the same order, so the hits are the same bit for bit);
    /// otherwise ray by ray. Returns whether the rays were walked as one packet.
    pub fn closest_hits_packet(&self, rays: &[RayInput], out: &mut [Option<TriangleHit>]) -> bool {
        self.hits_packet(rays, false, out)
    }

    /// The first hit each ray's own walk finds (an occlusion query, whose first hit ends its
    /// search), for up to 8 rays at once, as [`TriangleBlas::closest_hits_packet`].
    pub fn first_hits_packet(&self, rays: &[RayInput], out: &mut [Option<TriangleHit>]) -> bool {
        self.hits_packet(rays, true, out)
    }

    /// The first hit along `ray` in the walk's order (the first hit ends the search).
    pub fn first_hit(&self, ray: &RayInput) -> Option<TriangleHit> {
        self.hit(ray, true)
    }

    /// The closest hit, or with `first` the first one the walk finds.
    #[inline]
    fn hit(&self, ray: &RayInput, first: bool) -> Option<TriangleHit> {
        let mut best = None;
        self.for_each_hit(ray, |primitive, (t, barycentrics, front_face)| {
            best = Some(TriangleHit {
                t,
                barycentrics,
                primitive,
                front_face,
            });
            (!first).then_some(t)
        });
        best
    }

    fn hits_packet(&self, rays: &[RayInput], first: bool, out: &mut [Option<TriangleHit>]) -> bool {
        assert!(rays.len() <= 8 && out.len() >= rays.len());
        if rays.is_empty() {
            return false;
        }
        #[cfg(target_arch = "x86_64")]
        if let (Some(bvh), true) = (&self.bvh, std::is_x86_feature_detected!("avx2")) {
            // SAFETY: the CPU has AVX2.
            if let Some(packet) = unsafe { traverse::Packet8::from_rays(rays) } {
                for o in out[..rays.len()].iter_mut() {
                    *o = None;
                }
                // SAFETY: as above.
                unsafe { self.walk_packet(bvh, &packet, rays, first, out) };
                return true;
            }
        }
        for (k, r) in rays.iter().enumerate() {
            out[k] = self.hit(r, first);
        }
        false
    }

    /// Walks `packet` (its lanes are `rays[k]`, lanes past the rays repeat the last one) and
    /// sets `out[k]` of each lane that hits (the others are left as they are).
    ///
    /// # Safety
    /// The CPU must have AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn walk_packet(
        &self,
        bvh: &CwBvh,
        packet: &traverse::Packet8,
        rays: &[RayInput],
        first: bool,
        out: &mut [Option<TriangleHit>],
    ) {
        let ray = |k: usize| &rays[k.min(rays.len().saturating_sub(1))];
        let od = |k: usize| {
            let r = ray(k);
            (Vec3A::from_array(r.origin), Vec3A::from_array(r.direction))
        };
        let tmin: [f32; 8] = std::array::from_fn(|k| ray(k).tmin);
        let mut tmax: [f32; 8] = std::array::from_fn(|k| ray(k).tmax);
        let test = self.test;
        // The watertight test of a triangle for all its lanes at once, where the lanes
        // share their shear axes (neighbouring rays nearly always do); else lane by lane.
        let wide = if test == TriangleTest::Watertight {
            // The packet holds the origins as lanes already (those of the same `ray(k)`).
            let dir: [[f32; 8]; 3] =
                std::array::from_fn(|a| std::array::from_fn(|k| ray(k).direction[a]));
            // SAFETY: the caller's CPU has AVX2.
            unsafe { triangle::ShearedPacket::from_lanes(&packet.origin, &dir) }
        } else {
            None
        };
        let sheared: Option<[ShearedRay; 8]> = wide.is_none().then(|| {
            std::array::from_fn(|k| {
                let (o, d) = od(k);
                ShearedRay::new(o, d)
            })
        });
        // SAFETY: the caller's CPU has AVX2.
        unsafe {
            let touch = |id: u32| prefetch::item(&self.leaf_triangles, id as usize);
            // Hits hold the leaf-order index until the walk is over: the mesh index is looked up
            // once per lane that hit, not once per candidate.
            let mut hit_lanes = 0u8;
            traverse::traverse_packet8(bvh, packet, &mut tmax, touch, |lanes, id, tmax| {
                let v = &self.leaf_triangles[id as usize];
                let mut ended = 0u8;
                if let Some(w) = &wide {
                    let h = w.intersect(lanes, &tmin, tmax, v);
                    hit_lanes |= h.hit & lanes;
                    let mut m = h.hit & lanes;
                    while m != 0 {
                        let k = m.trailing_zeros() as usize;
                        m &= m - 1;
                        out[k] = Some(TriangleHit {
                            t: h.t[k],
                            barycentrics: [h.b1[k], h.b2[k]],
                            primitive: id,
                            front_face: h.front & (1 << k) != 0,
                        });
                        tmax[k] = h.t[k];
                    }
                    if first {
                        ended = h.hit & lanes;
                    }
                    return ended;
                }
                let Some(sheared) = &sheared else {
                    unreachable!("lanes are sheared one by one where they are not together")
                };
                let mut m = lanes;
                while m != 0 {
                    let k = m.trailing_zeros() as usize;
                    m &= m - 1;
                    if let Some((t, barycentrics, front_face)) =
                        sheared[k].intersect_with(test, rays[k].tmin, tmax[k], v)
                    {
                        out[k] = Some(TriangleHit {
                            t,
                            barycentrics,
                            primitive: id,
                            front_face,
                        });
                        tmax[k] = t;
                        hit_lanes |= 1 << k;
                        if first {
                            ended |= 1 << k;
                        }
                    }
                }
                ended
            });
            let mut m = hit_lanes;
            while m != 0 {
                let k = m.trailing_zeros() as usize;
                m &= m - 1;
                if let Some(h) = &mut out[k] {
                    h.primitive = self.leaf_index[h.primitive as usize];
                }
            }
        };
    }

    /// The triangle test this structure uses.
    pub fn test(&self) -> TriangleTest {
        self.test
    }

    /// How many triangles no ray can hit: `(with a NaN or infinite coordinate, degenerate)`.
    pub fn unhittable(&self) -> (u32, u32) {
        (self.nonfinite, self.degenerate)
    }
}

/// A bottom-level structure over procedural AABBs (`D3D12_RAYTRACING_AABB`: min then max).
pub struct AabbBlas {
    bvh: Option<CwBvh>,
    boxes: Vec<[f32; 6]>,
    active: Vec<u32>,
}

impl std::fmt::Debug for AabbBlas {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AabbBlas")
            .field("boxes", &self.boxes.len())
            .finish_non_exhaustive()
    }
}

impl AabbBlas {
    /// Builds the BVH. A box with NaN `MinX` is inactive; an inverted box is a point at its
    /// centre (fact sheet §6).
    pub fn build(boxes: &[[f32; 6]]) -> Result<AabbBlas, SceneError> {
        AabbBlas::build_with(boxes, &BuildOptions::default())
    }

    /// Builds the BVH with `options` (the triangle test does not apply).
    pub fn build_with(boxes: &[[f32; 6]], options: &BuildOptions) -> Result<AabbBlas, SceneError> {
        let mut active = Vec::new();
        let mut aabbs = Vec::new();
        for (i, b) in boxes.iter().enumerate() {
            if b[0].is_nan() || b.iter().any(|v| v.is_infinite() || v.is_nan()) {
                continue;
            }
            if let Some(&value) = b.iter().find(|c| c.abs() > MAX_COORDINATE) {
                return Err(SceneError::CoordinateOutOfRange {
                    what: "box",
                    index: i,
                    value,
                });
            }
            let (lo, hi) = normalized_box(b);
            active.push(i as u32);
            aabbs.push(obvhs::aabb::Aabb::new(lo, hi));
        }
        let bvh = (!aabbs.is_empty()).then(|| {
            convert::build(
                &aabbs,
                options.quality.params(),
                &mut BuildPhases::default(),
            )
        });
        Ok(AabbBlas {
            bvh,
            boxes: boxes.to_vec(),
            active,
        })
    }

    /// Every box the ray's segment `[tmin, tmax]` touches, in a fixed order, as `(index, t_enter)`.
    /// `visit` returns the new `tmax` (or a negative value to stop).
    pub fn candidates(&self, ray: &RayInput, visit: impl FnMut(u32, f32) -> f32) {
        self.candidates_with(ray, &(), visit)
    }

    /// [`AabbBlas::candidates`], counting its work in `count`.
    fn candidates_with(
        &self,
        ray: &RayInput,
        count: &impl Count,
        mut visit: impl FnMut(u32, f32) -> f32,
    ) {
        let Some(bvh) = &self.bvh else { return };
        let origin = Vec3A::from_array(ray.origin);
        let br = BoxRay::new(origin, Vec3A::from_array(ray.direction));
        // The BVH's extent never shrinks: procedural hits are decided by the shader, at
        // `t <= tmax` inclusive; only the box test below uses the current extent.
        let mut tmax = ray.tmax;
        traverse::traverse(bvh, &br, ray.tmin, ray.tmax, count, |id, _| {
            count.aabb();
            let b = self.active[bvh.primitive_indices[id as usize] as usize];
            let (lo, hi) = normalized_box(&self.boxes[b as usize]);
            if let Some(t) = br.slab(lo, hi, ray.tmin, tmax) {
                let nt = visit(b, t);
                if nt < 0.0 {
                    return None;
                }
                tmax = nt;
            }
            Some(ray.tmax)
        });
    }
}

fn normalized_box(b: &[f32; 6]) -> (Vec3A, Vec3A) {
    let lo = Vec3A::new(b[0], b[1], b[2]);
    let hi = Vec3A::new(b[3], b[4], b[5]);
    let c = (lo + hi) * 0.5;
    // An inverted axis collapses to the centre.
    let fix = |l: f32, h: f32, c: f32| if l > h { (c, c) } else { (l, h) };
    let (x0, x1) = fix(lo.x, hi.x, c.x);
    let (y0, y1) = fix(lo.y, hi.y, c.y);
    let (z0, z1) = fix(lo.z, hi.z, c.z);
    (Vec3A::new(x0, y0, z0), Vec3A::new(x1, y1, z1))
}

/// The geometry of one entry of a bottom-level structure.
#[derive(Debug)]
pub enum Geometry {
    /// Triangles.
    Triangles(TriangleBlas),
    /// Procedural boxes.
    Aabbs(AabbBlas),
}

/// One geometry with its `D3D12_RAYTRACING_GEOMETRY_FLAGS`.
#[derive(Debug)]
pub struct BlasGeometry {
    /// The primitives.
    pub geometry: Geometry,
    /// `OPAQUE`
    pub opaque: bool,
    /// `NO_DUPLICATE_ANYHIT_INVOCATION` (always honoured: every primitive is stored once).
    pub no_duplicate_anyhit: bool,
    /// An opacity micromap array linked to the triangles (DXR 1.2): where it applies, it
    /// replaces `opaque`.
    pub omm: Option<GeometryOmm>,
}

/// A bottom-level acceleration structure: geometries in build order (their index is
/// `GeometryIndex()`).
#[derive(Debug, Default)]
pub struct Blas {
    /// The geometries.
    pub geometries: Vec<BlasGeometry>,
}

impl Blas {
    /// World-space bounds of the whole structure under a 3×4 transform, or `None` when empty.
    fn bounds(&self, m: &[[f32; 4]; 3]) -> Option<(Vec3A, Vec3A)> {
        let mut lo = Vec3A::splat(f32::INFINITY);
        let mut hi = Vec3A::splat(f32::NEG_INFINITY);
        let mut any = false;
        let mut add = |p: Vec3A| {
            let w = transform_point(m, p);
            lo = lo.min(w);
            hi = hi.max(w);
            any = true;
        };
        for g in &self.geometries {
            match &g.geometry {
                Geometry::Triangles(t) => {
                    for v in t.triangles.iter().flatten() {
                        if v.is_finite() {
                            add(*v);
                        }
                    }
                }
                Geometry::Aabbs(a) => {
                    for b in &a.active {
                        let (l, h) = normalized_box(&a.boxes[*b as usize]);
                        for i in 0..8 {
                            add(Vec3A::new(
                                if i & 1 == 0 { l.x } else { h.x },
                                if i & 2 == 0 { l.y } else { h.y },
                                if i & 4 == 0 { l.z } else { h.z },
                            ));
                        }
                    }
                }
            }
        }
        // The corners are transformed in f32, and the object-space ray the BLAS is traced
        // with is a rounded transform of the world ray: widen by a few hundred ulps of the
        // box's magnitude so the world-space cull never removes what the object-space test
        // would hit (for an identity transform both are exact).
        let pad = (lo.abs().max(hi.abs()) + (hi - lo)) * (256.0 * f32::EPSILON);
        any.then_some((lo - pad, hi + pad))
    }
}

/// `D3D12_RAYTRACING_INSTANCE_DESC` (fact sheet §7).
#[derive(Clone, Debug)]
pub struct Instance {
    /// Row-major object → world transform.
    pub transform: [[f32; 4]; 3],
    /// `InstanceID` (24 bits).
    pub id: u32,
    /// `InstanceMask` (8 bits).
    pub mask: u32,
    /// `InstanceContributionToHitGroupIndex` (24 bits).
    pub contribution: u32,
    /// `D3D12_RAYTRACING_INSTANCE_FLAGS` (8 bits).
    pub flags: u32,
    /// The bottom-level structure; `None` is an inactive instance.
    pub blas: Option<std::sync::Arc<Blas>>,
}

/// The identity transform.
pub const IDENTITY: [[f32; 4]; 3] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
];

fn transform_point(m: &[[f32; 4]; 3], p: Vec3A) -> Vec3A {
    Vec3A::new(
        m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3],
        m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3],
        m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3],
    )
}

fn transform_vector(m: &[[f32; 4]; 3], v: Vec3A) -> Vec3A {
    Vec3A::new(
        m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
        m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
        m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z,
    )
}

/// The inverse of an affine 3×4 transform (computed in f64), or `None` when it is singular.
#[allow(clippy::needless_range_loop)] // index arithmetic reads like the formula
pub fn invert_affine(m: &[[f32; 4]; 3]) -> Option<[[f32; 4]; 3]> {
    let a = |r: usize, c: usize| m[r][c] as f64;
    let det = a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1))
        - a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0))
        + a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let mut r = [[0.0f64; 4]; 3];
    r[0][0] = (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) * inv;
    r[0][1] = (a(0, 2) * a(2, 1) - a(0, 1) * a(2, 2)) * inv;
    r[0][2] = (a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1)) * inv;
    r[1][0] = (a(1, 2) * a(2, 0) - a(1, 0) * a(2, 2)) * inv;
    r[1][1] = (a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0)) * inv;
    r[1][2] = (a(0, 2) * a(1, 0) - a(0, 0) * a(1, 2)) * inv;
    r[2][0] = (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0)) * inv;
    r[2][1] = (a(0, 1) * a(2, 0) - a(0, 0) * a(2, 1)) * inv;
    r[2][2] = (a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0)) * inv;
    for i in 0..3 {
        r[i][3] = -(r[i][0] * a(0, 3) + r[i][1] * a(1, 3) + r[i][2] * a(2, 3));
    }
    let mut out = [[0.0f32; 4]; 3];
    for i in 0..3 {
        for j in 0..4 {
            out[i][j] = r[i][j] as f32;
        }
    }
    Some(out)
}

/// What a traversal visitor decides about a candidate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Decision {
    /// Not a hit; go on.
    Ignore,
    /// A committed hit at this `t`: later candidates must be closer.
    Commit(f32),
    /// Stop the whole traversal (the last commit stands).
    End,
}

/// A candidate primitive found along the ray.
#[derive(Clone, Copy, Debug)]
pub struct Candidate {
    /// Index of the instance in the top-level structure.
    pub instance: u32,
    /// Index of the geometry in its bottom-level structure.
    pub geometry: u32,
    /// Index of the primitive in its geometry.
    pub primitive: u32,
    /// For triangles: `(t, barycentrics, front_face)` (facing before instance flags); for boxes,
    /// `None`.
    pub triangle: Option<(f32, [f32; 2], bool)>,
    /// For boxes: where the ray enters.
    pub box_enter: f32,
}

/// A prepared instance: its inverse transform and world bounds.
#[derive(Debug)]
pub struct PreparedInstance {
    /// The description.
    pub desc: Instance,
    /// World → object.
    pub world_to_object: [[f32; 4]; 3],
    /// `world_to_object` is the identity: object rays are the world rays, bit for bit (the
    /// product would turn a −0 component into +0).
    identity: bool,
    bounds: Option<(Vec3A, Vec3A)>,
}

impl PreparedInstance {
    /// The instance's structure when the ray's mask selects it and the segment `[tmin, tmax]`
    /// enters its world box (`world` is the ray prepared for box tests).
    fn entered(&self, world: &BoxRay, ray: &RayInput, mask: u32, tmax: f32) -> Option<&Blas> {
        if (self.desc.mask & mask & 0xFF) == 0 {
            return None;
        }
        let (Some(blas), Some((lo, hi))) = (&self.desc.blas, self.bounds) else {
            return None;
        };
        world.slab(lo, hi, ray.tmin, tmax)?;
        Some(blas)
    }
}

/// A top-level acceleration structure.
#[derive(Debug, Default)]
pub struct Tlas {
    /// Instances in index order (`InstanceIndex()`).
    pub instances: Vec<PreparedInstance>,
    summary: TlasSummary,
    /// The world boxes of the active instances, when there are at most
    /// [`Tlas::FEW_INSTANCES`] instances (for [`Tlas::enters_no_instance`]); `None` otherwise.
    few: Option<Vec<InstanceBox>>,
}

/// An active instance's world box and mask, packed for [`Tlas::enters_no_instance`].
#[derive(Clone, Copy, Debug)]
struct InstanceBox {
    lo: Vec3A,
    hi: Vec3A,
    mask: u32,
}

/// What a whole top-level structure can present to a ray, for choosing a traversal: a ray that
/// can only meet opaque triangles needs no candidate visitor.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TlasSummary {
    /// Some active instance holds procedural boxes.
    pub has_boxes: bool,
    /// Every triangle of every active instance is opaque before ray flags (geometry `OPAQUE`
    /// or instance `FORCE_OPAQUE`, and no instance `FORCE_NON_OPAQUE` over it).
    pub opaque: bool,
    /// The largest `InstanceContributionToHitGroupIndex` (24 bits) of an active instance.
    pub max_contribution: u32,
    /// The most geometries in one active instance's bottom-level structure.
    pub max_geometries: u32,
    /// Some active instance without `DISABLE_OMMS` holds triangles with an opacity micromap.
    pub has_omm: bool,
}

/// `D3D12_RAYTRACING_INSTANCE_FLAGS` (fact sheet §3.4).
pub mod instance_flags {
    /// `TRIANGLE_CULL_DISABLE`
    pub const CULL_DISABLE: u32 = 0x1;
    /// `TRIANGLE_FRONT_COUNTERCLOCKWISE`
    pub const FRONT_CCW: u32 = 0x2;
    /// `FORCE_OPAQUE`
    pub const FORCE_OPAQUE: u32 = 0x4;
    /// `FORCE_NON_OPAQUE`
    pub const FORCE_NON_OPAQUE: u32 = 0x8;
    /// `FORCE_OMM_2_STATE`: 4-state micromaps read as 2-state (unknown-transparent is
    /// transparent, unknown-opaque opaque).
    pub const FORCE_OMM_2_STATE: u32 = 0x10;
    /// `DISABLE_OMMS`: the geometry's `OPAQUE` flag decides again.
    pub const DISABLE_OMMS: u32 = 0x20;
}

/// The nearest (or first) opaque triangle hit found by [`Tlas::nearest_triangle`] (`repr(C)`:
/// see [`TriangleHit`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct InstanceHit {
    /// Index of the instance in the top-level structure.
    pub instance: u32,
    /// Index of the geometry in its bottom-level structure.
    pub geometry: u32,
    /// The hit (`front_face` before instance flags).
    pub hit: TriangleHit,
}

impl Tlas {
    /// Prepares instances (inverse transforms and bounds). An instance with a singular transform
    /// is inactive.
    pub fn build(instances: Vec<Instance>) -> Tlas {
        let instances = instances
            .into_iter()
            .map(|desc| {
                let inv = invert_affine(&desc.transform);
                let bounds = match (&desc.blas, inv) {
                    (Some(b), Some(_)) => b.bounds(&desc.transform),
                    _ => None,
                };
                PreparedInstance {
                    world_to_object: inv.unwrap_or(IDENTITY),
                    identity: inv == Some(IDENTITY),
                    desc,
                    bounds,
                }
            })
            .collect::<Vec<_>>();
        let mut summary = TlasSummary {
            opaque: true,
            ..TlasSummary::default()
        };
        for inst in &instances {
            let (Some(blas), Some(_)) = (&inst.desc.blas, inst.bounds) else {
                continue;
            };
            let flags = inst.desc.flags;
            for g in &blas.geometries {
                match g.geometry {
                    Geometry::Aabbs(_) => summary.has_boxes = true,
                    Geometry::Triangles(_) => {
                        summary.has_omm |=
                            g.omm.is_some() && flags & instance_flags::DISABLE_OMMS == 0;
                        // Opacity in the order of fact sheet §5.6 (FORCE_OPAQUE wins).
                        let opaque = flags & instance_flags::FORCE_OPAQUE != 0
                            || (flags & instance_flags::FORCE_NON_OPAQUE == 0 && g.opaque);
                        summary.opaque &= opaque;
                    }
                }
            }
            summary.max_contribution = summary
                .max_contribution
                .max(inst.desc.contribution & 0xFF_FFFF);
            summary.max_geometries = summary.max_geometries.max(blas.geometries.len() as u32);
        }
        let few = (instances.len() <= Self::FEW_INSTANCES).then(|| {
            instances
                .iter()
                .filter_map(|inst| {
                    let (Some(_), Some((lo, hi))) = (&inst.desc.blas, inst.bounds) else {
                        return None;
                    };
                    Some(InstanceBox {
                        lo,
                        hi,
                        mask: inst.desc.mask,
                    })
                })
                .collect()
        });
        Tlas {
            instances,
            summary,
            few,
        }
    }

    /// What the structure can present to a ray.
    pub fn summary(&self) -> TlasSummary {
        self.summary
    }

    /// The build stages' times summed over the triangle structures the instances use (a
    /// structure shared by several instances was built once and counts once).
    pub fn build_phases(&self) -> BuildPhases {
        let mut seen = std::collections::HashSet::new();
        let mut sum = BuildPhases::default();
        for blas in self.instances.iter().filter_map(|i| i.desc.blas.as_ref()) {
            if !seen.insert(std::sync::Arc::as_ptr(blas)) {
                continue;
            }
            for g in &blas.geometries {
                if let Geometry::Triangles(t) = &g.geometry {
                    sum += t.phases;
                }
            }
        }
        sum
    }

    /// World-space bounds of every active instance, as (min, max).
    pub fn bounds(&self) -> Option<([f32; 3], [f32; 3])> {
        let mut acc: Option<(Vec3A, Vec3A)> = None;
        for i in &self.instances {
            if let Some((lo, hi)) = i.bounds {
                acc = Some(match acc {
                    None => (lo, hi),
                    Some((a, b)) => (a.min(lo), b.max(hi)),
                });
            }
        }
        acc.map(|(a, b)| (a.to_array(), b.to_array()))
    }

    /// The object-space ray of `instance`.
    pub fn object_ray(&self, instance: u32, ray: &RayInput) -> RayInput {
        let inst = &self.instances[instance as usize];
        if inst.identity {
            return *ray;
        }
        let m = &inst.world_to_object;
        RayInput {
            origin: transform_point(m, Vec3A::from_array(ray.origin)).to_array(),
            direction: transform_vector(m, Vec3A::from_array(ray.direction)).to_array(),
            tmin: ray.tmin,
            tmax: ray.tmax,
        }
    }

    /// Visits every candidate along `ray` in a fixed order: instances in index order (those whose
    /// mask passes), geometries in build order, primitives in BVH order. Triangles are tested
    /// watertight against the current extent (`tmin < t < tmax`); boxes are reported when the
    /// segment touches them. The visitor shrinks the extent by committing.
    pub fn traverse(
        &self,
        ray: &RayInput,
        mask: u32,
        skip_triangles: bool,
        skip_boxes: bool,
        visit: &mut dyn FnMut(&Candidate, &RayInput) -> Decision,
    ) {
        self.traverse_with(ray, mask, skip_triangles, skip_boxes, &(), visit)
    }

    /// [`Tlas::traverse`], counting the bottom-level walks' work in `counter`.
    pub fn traverse_counted(
        &self,
        ray: &RayInput,
        mask: u32,
        skip_triangles: bool,
        skip_boxes: bool,
        counter: &WalkCounter,
        visit: &mut dyn FnMut(&Candidate, &RayInput) -> Decision,
    ) {
        self.traverse_with(ray, mask, skip_triangles, skip_boxes, counter, visit)
    }

    fn traverse_with(
        &self,
        ray: &RayInput,
        mask: u32,
        skip_triangles: bool,
        skip_boxes: bool,
        count: &impl Walks,
        visit: &mut dyn FnMut(&Candidate, &RayInput) -> Decision,
    ) {
        let mut tmax = ray.tmax;
        let world = BoxRay::new(
            Vec3A::from_array(ray.origin),
            Vec3A::from_array(ray.direction),
        );
        for (ii, inst) in self.instances.iter().enumerate() {
            let Some(blas) = inst.entered(&world, ray, mask, tmax) else {
                continue;
            };
            let mut oray = self.object_ray(ii as u32, ray);
            for (gi, g) in blas.geometries.iter().enumerate() {
                oray.tmax = tmax;
                let mut ended = false;
                match &g.geometry {
                    Geometry::Triangles(t) if !skip_triangles => {
                        let mut each = |prim, th| {
                            let c = Candidate {
                                instance: ii as u32,
                                geometry: gi as u32,
                                primitive: prim,
                                triangle: Some(th),
                                box_enter: 0.0,
                            };
                            match visit(&c, &oray) {
                                Decision::Ignore => Some(tmax),
                                Decision::Commit(t) => {
                                    tmax = t;
                                    Some(t)
                                }
                                Decision::End => {
                                    ended = true;
                                    None
                                }
                            }
                        };
                        count.triangles(t, &oray, &mut each);
                    }
                    Geometry::Aabbs(a) if !skip_boxes => {
                        let each = |prim, enter| {
                            let c = Candidate {
                                instance: ii as u32,
                                geometry: gi as u32,
                                primitive: prim,
                                triangle: None,
                                box_enter: enter,
                            };
                            match visit(&c, &oray) {
                                Decision::Ignore => tmax,
                                Decision::Commit(t) => {
                                    tmax = t;
                                    t
                                }
                                Decision::End => {
                                    ended = true;
                                    -1.0
                                }
                            }
                        };
                        a.candidates_with(&oray, count, each);
                    }
                    _ => {}
                }
                if ended {
                    return;
                }
            }
        }
    }
}

impl Tlas {
    /// The traversal of a ray that treats every triangle as an opaque hit and ignores boxes:
    /// the nearest triangle hit, or with `first` the first one found. It visits candidates in
    /// the order of [`Tlas::traverse`] and commits as a visitor that commits every triangle
    /// would, so both give the same hit; it only skips the visitor (the fast path of a TraceRay
    /// that can meet nothing but opaque triangles without culling). The walk is the one compiled
    /// function `TriangleBlas::candidates` both use (inlined here with its visitor it took 1%
    /// more instructions, callgrind on the bunny).
    pub fn nearest_triangle(&self, ray: &RayInput, mask: u32, first: bool) -> Option<InstanceHit> {
        self.nearest_triangle_with(ray, mask, first, &())
    }

    /// Whether `ray` (a valid ray: [`RayInput::is_valid`]) enters the box of no instance that
    /// `mask` selects, by the test every walk makes of each instance first (at the ray's own
    /// extent, which a walk only shortens): such a ray hits nothing. Told only for structures
    /// of up to [`Tlas::FEW_INSTANCES`] instances (`false` for larger ones), so that it is cheap
    /// next to a walk.
    ///
    /// The three slabs are tested as one vector, with the operations of [`BoxRay::slab`] on
    /// each axis: the entry is the greatest of `tmin` and the axes' entries, the exit the least
    /// of the scaled `tmax` and their exits, where an axis whose distance is NaN (the ray lies
    /// in the slab's plane) drops out, as `f32::max`/`min` drop it there. So the verdict is
    /// that test's, ray for ray (a unit test compares them).
    pub fn enters_no_instance(&self, ray: &RayInput, mask: u32) -> bool {
        let Some(few) = &self.few else {
            return false;
        };
        let origin = Vec3A::from_array(ray.origin);
        // As `BoxRay::new`: a −0 component counts as +0.
        let dir = Vec3A::from_array(ray.direction) + Vec3A::ZERO;
        let inv = Vec3A::ONE / dir;
        let neg = dir.cmplt(Vec3A::ZERO);
        let tmin = Vec3A::splat(ray.tmin);
        let tmax = Vec3A::splat(ray.tmax * traverse::FAR_SCALE);
        few.iter().all(|b| {
            if b.mask & mask & 0xFF == 0 {
                return true;
            }
            let near = Vec3A::select(neg, b.hi, b.lo);
            let far = Vec3A::select(neg, b.lo, b.hi);
            let tn = (near - origin) * inv;
            let tf = (far - origin) * inv * traverse::FAR_SCALE;
            let t0 = Vec3A::select(tn.is_nan_mask(), tmin, tn.max(tmin)).max_element();
            let t1 = Vec3A::select(tf.is_nan_mask(), tmax, tf.min(tmax)).min_element();
            t0 > t1
        })
    }

    /// The most instances [`Tlas::enters_no_instance`] tests.
    pub const FEW_INSTANCES: usize = 4;

    /// [`Tlas::nearest_triangle`], counting the bottom-level walks' work in `counter`.
    pub fn nearest_triangle_counted(
        &self,
        ray: &RayInput,
        mask: u32,
        first: bool,
        counter: &WalkCounter,
    ) -> Option<InstanceHit> {
        self.nearest_triangle_with(ray, mask, first, counter)
    }

    /// [`Tlas::nearest_triangle`] of up to 8 rays, into `out`. Instances and geometries are
    /// taken in the same order as there, each with the rays that enter its box; each triangle
    /// geometry's rays are walked as one packet ([`TriangleBlas::closest_hits_packet`] or, with
    /// `first`, [`TriangleBlas::first_hits_packet`]: the same hits bit for bit), each ray with
    /// the extent its own walk would have at that point. Returns how many of the rays took at
    /// least one packet walk.
    pub fn nearest_triangles_packet(
        &self,
        rays: &[RayInput],
        mask: u32,
        first: bool,
        out: &mut [Option<InstanceHit>],
    ) -> usize {
        assert!(rays.len() <= 8 && out.len() >= rays.len());
        let n = rays.len();
        let none = RayInput {
            origin: [0.0; 3],
            direction: [0.0; 3],
            tmin: 0.0,
            tmax: 0.0,
        };
        if n == 0 {
            return 0;
        }
        #[cfg(target_arch = "x86_64")]
        if let Some(walked) = self.single_instance_packet(rays, mask, first, out) {
            return walked;
        }
        let mut tmax = [0.0f32; 8];
        for (k, ray) in rays.iter().enumerate() {
            out[k] = None;
            tmax[k] = ray.tmax;
        }
        // Each ray's box-test form, once (lanes past the rays repeat the last one, unused).
        let worlds: [BoxRay; 8] = std::array::from_fn(|k| {
            let ray = &rays[k.min(n - 1)];
            BoxRay::new(
                Vec3A::from_array(ray.origin),
                Vec3A::from_array(ray.direction),
            )
        });
        // Lanes whose first hit ended their search.
        let mut ended = [false; 8];
        let mut packed = [false; 8];
        for (ii, inst) in self.instances.iter().enumerate() {
            let mut lanes = [0usize; 8];
            let mut orays = [none; 8];
            let mut m = 0;
            let mut blas = None;
            for k in 0..n {
                if ended[k] {
                    continue;
                }
                if let Some(b) = inst.entered(&worlds[k], &rays[k], mask, tmax[k]) {
                    blas = Some(b);
                    lanes[m] = k;
                    orays[m] = self.object_ray(ii as u32, &rays[k]);
                    m += 1;
                }
            }
            let Some(blas) = blas else { continue };
            for (gi, g) in blas.geometries.iter().enumerate() {
                let Geometry::Triangles(t) = &g.geometry else {
                    continue;
                };
                // The rays still searching, each with the extent its own walk has here.
                let mut sub = [0usize; 8];
                let mut prays = [none; 8];
                let mut q = 0;
                for j in 0..m {
                    let k = lanes[j];
                    if !ended[k] {
                        prays[q] = RayInput {
                            tmax: tmax[k],
                            ..orays[j]
                        };
                        sub[q] = k;
                        q += 1;
                    }
                }
                if q == 0 {
                    break;
                }
                let mut hits = [None; 8];
                let walked = t.hits_packet(&prays[..q], first, &mut hits);
                if walked {
                    for &k in &sub[..q] {
                        packed[k] = true;
                    }
                }
                for (j, &k) in sub[..q].iter().enumerate() {
                    if let Some(hit) = hits[j] {
                        tmax[k] = hit.t;
                        out[k] = Some(InstanceHit {
                            instance: ii as u32,
                            geometry: gi as u32,
                            hit,
                        });
                        ended[k] = first;
                    }
                }
            }
        }
        packed.iter().filter(|&&p| p).count()
    }

    /// [`Tlas::nearest_triangles_packet`] for the common structure, one identity instance of
    /// one triangle geometry, with rays of one octant: the packet is made from the rays at
    /// once and tested against the instance's box as lanes (the same operations as each ray's
    /// `BoxRay` and slab test), and the lanes that enter are walked in place. `None` when the
    /// structure or the rays are not of that kind.
    #[cfg(target_arch = "x86_64")]
    fn single_instance_packet(
        &self,
        rays: &[RayInput],
        mask: u32,
        first: bool,
        out: &mut [Option<InstanceHit>],
    ) -> Option<usize> {
        let [inst] = &self.instances[..] else {
            return None;
        };
        let blas = inst.desc.blas.as_ref()?;
        let (lo, hi) = inst.bounds?;
        let [g] = &blas.geometries[..] else {
            return None;
        };
        let Geometry::Triangles(t) = &g.geometry else {
            return None;
        };
        let bvh = t.bvh.as_ref()?;
        if !inst.identity || !std::is_x86_feature_detected!("avx2") {
            return None;
        }
        // SAFETY: the CPU has AVX2.
        let packet = unsafe { traverse::Packet8::from_rays(rays) }?;
        for o in out[..rays.len()].iter_mut() {
            *o = None;
        }
        if inst.desc.mask & mask & 0xFF == 0 {
            return Some(0);
        }
        // SAFETY: as above.
        let packet = unsafe { packet.entering(lo, hi, rays) };
        if packet.lanes == 0 {
            return Some(0);
        }
        let mut hits = [None; 8];
        // SAFETY: as above.
        unsafe { t.walk_packet(bvh, &packet, rays, first, &mut hits) };
        for (k, hit) in hits[..rays.len()].iter().enumerate() {
            if let Some(hit) = *hit {
                out[k] = Some(InstanceHit {
                    instance: 0,
                    geometry: 0,
                    hit,
                });
            }
        }
        Some(packet.lanes.count_ones() as usize)
    }

    #[inline]
    fn nearest_triangle_with(
        &self,
        ray: &RayInput,
        mask: u32,
        first: bool,
        count: &impl Walks,
    ) -> Option<InstanceHit> {
        let mut tmax = ray.tmax;
        let mut best = None;
        // The instance box test is kept for a single instance too: for a ray that misses the
        // box it is cheaper than the BVH's setup and root test.
        let world = BoxRay::new(
            Vec3A::from_array(ray.origin),
            Vec3A::from_array(ray.direction),
        );
        for (ii, inst) in self.instances.iter().enumerate() {
            let Some(blas) = inst.entered(&world, ray, mask, tmax) else {
                continue;
            };
            let mut oray = self.object_ray(ii as u32, ray);
            for (gi, g) in blas.geometries.iter().enumerate() {
                let Geometry::Triangles(t) = &g.geometry else {
                    continue;
                };
                oray.tmax = tmax;
                let mut end = false;
                let mut each = |primitive, (t, barycentrics, front_face)| {
                    tmax = t;
                    best = Some(InstanceHit {
                        instance: ii as u32,
                        geometry: gi as u32,
                        hit: TriangleHit {
                            t,
                            barycentrics,
                            primitive,
                            front_face,
                        },
                    });
                    end = first;
                    (!first).then_some(t)
                };
                count.triangles(t, &oray, &mut each);
                if end {
                    return best;
                }
            }
        }
        best
    }
}

impl TriangleBlas {
    /// Every triangle hit within the extent, in BVH order. `visit` gets the triangle index and
    /// `(t, barycentrics, front_face)` and returns the new `tmax`, or `None` to stop.
    pub fn candidates(&self, ray: &RayInput, visit: &mut dyn FnMut(u32, TriHit) -> Option<f32>) {
        self.for_each_hit_with(ray, &(), visit);
    }

    /// [`TriangleBlas::candidates`], counting its work in `counter`.
    pub fn candidates_counted(
        &self,
        ray: &RayInput,
        counter: &WalkCounter,
        visit: &mut dyn FnMut(u32, TriHit) -> Option<f32>,
    ) {
        self.for_each_hit_with(ray, counter, visit);
    }

    /// [`TriangleBlas::candidates`] with the visitor inlined.
    #[inline]
    pub fn for_each_hit(&self, ray: &RayInput, visit: impl FnMut(u32, TriHit) -> Option<f32>) {
        self.for_each_hit_with(ray, &(), visit)
    }

    #[inline]
    fn for_each_hit_with(
        &self,
        ray: &RayInput,
        count: &impl Count,
        mut visit: impl FnMut(u32, TriHit) -> Option<f32>,
    ) {
        let Some(bvh) = &self.bvh else { return };
        let origin = Vec3A::from_array(ray.origin);
        let dir = Vec3A::from_array(ray.direction);
        let br = BoxRay::new(origin, dir);
        let sheared = ShearedRay::new(origin, dir);
        let test = self.test;
        traverse::traverse(bvh, &br, ray.tmin, ray.tmax, count, |id, tmax| {
            count.triangle();
            let tri = self.leaf_index[id as usize];
            let v = &self.leaf_triangles[id as usize];
            match sheared.intersect_with(test, ray.tmin, tmax, v) {
                Some(h) => visit(tri, h),
                None => Some(tmax),
            }
        });
    }
}

/// A triangle as the builder bounds it (obvhs's `Triangle::aabb`, so the tree is the one
/// built from obvhs triangles) and as the walk reads it.
#[derive(Clone, Copy)]
#[repr(transparent)]
struct Tri([Vec3A; 3]);

impl obvhs::Boundable for Tri {
    #[inline(always)]
    fn aabb(&self) -> obvhs::aabb::Aabb {
        let [v0, v1, v2] = self.0;
        Triangle { v0, v1, v2 }.aabb()
    }
}

/// How much work the BVH builder does (obvhs's presets; spatial pre-splits are never used, so
/// every primitive is stored once and any-hit shaders never see duplicates).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BvhQuality {
    /// A quick build (`fast_build`).
    Fast,
    /// The default (`medium_build`).
    #[default]
    Medium,
    /// A slower build with more reinsertion and a finer sort (`slow_build` without pre-splits).
    High,
}

impl BvhQuality {
    /// The name used by run files and the command line.
    pub fn name(self) -> &'static str {
        match self {
            BvhQuality::Fast => "fast",
            BvhQuality::Medium => "medium",
            BvhQuality::High => "high",
        }
    }

    /// Parses [`BvhQuality::name`].
    pub fn from_name(s: &str) -> Option<BvhQuality> {
        [BvhQuality::Fast, BvhQuality::Medium, BvhQuality::High]
            .into_iter()
            .find(|q| q.name() == s)
    }

    /// obvhs's build parameters for this preset.
    pub fn params(self) -> BvhBuildParams {
        match self {
            BvhQuality::Fast => BvhBuildParams::fast_build(),
            BvhQuality::Medium => BvhBuildParams::medium_build(),
            BvhQuality::High => BvhBuildParams {
                pre_split: false,
                ..BvhBuildParams::slow_build()
            },
        }
    }
}

/// How bottom-level structures are built and tested.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct BuildOptions {
    /// BVH build quality.
    pub quality: BvhQuality,
    /// The ray/triangle test.
    pub test: TriangleTest,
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

    /// Rays through the shared diagonal, slanted in every direction, hit exactly one of the
    /// two triangles; flipping both windings does not change which; the owner does not
    /// depend on the order the triangles are tested in.
    #[test]
    fn shared_edge_is_hit_exactly_once() {
        let m = quad();
        let tri = |idx: &[u32; 3], flip: bool| {
            let mut v = idx.map(|k| Vec3A::from_array(m.positions[k as usize]));
            if flip {
                v.swap(1, 2);
            }
            v
        };
        let mut rng = stress::Rng::new(11);
        for i in 0..4096 {
            let s = -0.9 + 1.8 * (i % 64) as f32 / 63.0;
            let target = Vec3A::new(s, s, 1.0);
            let d = rng.direction();
            let origin = target - Vec3A::from(d.as_vec3()) * 3.0;
            let dir = target - origin;
            let owner = |flip: bool| -> Vec<usize> {
                (0..2)
                    .filter(|&k| {
                        intersect_triangle(
                            origin,
                            dir,
                            0.0,
                            f32::INFINITY,
                            tri(&m.indices[k], flip),
                        )
                        .is_some()
                    })
                    .collect()
            };
            let a = owner(false);
            assert_eq!(a.len(), 1, "ray {i} through ({s}, {s}) hits {a:?}");
            assert_eq!(owner(true), a, "winding flip changed the owner");
        }
    }

    /// Front faces (clockwise seen from the origin) are `n · d < 0` for the geometric normal,
    /// the rule of fact sheet §5.7, in all three tests.
    #[test]
    fn facing_matches_the_geometric_normal_in_every_test() {
        let mut rng = stress::Rng::new(12);
        let mut n = 0;
        while n < 2000 {
            let v = [0, 1, 2].map(|_| Vec3A::from(rng.direction().as_vec3()));
            let normal = (v[1] - v[0]).cross(v[2] - v[0]);
            let c = (v[0] + v[1] + v[2]) / 3.0;
            let origin = Vec3A::from((rng.direction() * 4.0).as_vec3());
            let dir = c - origin;
            let nd = normal.dot(dir);
            if nd.abs() < 0.05 || normal.length() < 0.1 {
                continue;
            }
            let ray = ShearedRay::new(origin, dir);
            for test in [
                TriangleTest::Watertight,
                TriangleTest::Fast,
                TriangleTest::Reference,
            ] {
                let h = ray.intersect_with(test, 0.0, f32::INFINITY, &v).unwrap();
                assert_eq!(h.2, nd < 0.0, "{test:?} {v:?}");
                assert!((h.0 - 1.0).abs() < 1e-4, "{test:?} t = {}", h.0);
                assert!((h.1[0] - 1.0 / 3.0).abs() < 1e-4 && (h.1[1] - 1.0 / 3.0).abs() < 1e-4);
            }
            n += 1;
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
    fn negative_zero_direction_components_still_hit() {
        // A mirroring instance turns +0.0 into -0.0 in the object-space direction.
        let blas = TriangleBlas::build(&quad()).unwrap();
        let mut r = ray(0.0, 0.0);
        r.direction = [-0.0, -0.0, 1.0];
        assert!(blas.closest_hit(&r).is_some());
        let mut n = 0;
        blas.candidates(&r, &mut |_, h| {
            n += 1;
            Some(h.0)
        });
        assert!(n > 0);
    }

    /// Coordinates the builder cannot bound are an error naming the primitive, never a panic;
    /// 2^62 itself still builds.
    #[test]
    fn extreme_coordinates_are_an_error() {
        let mesh = |e: f32| TriangleMesh {
            positions: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [-e, -e, 0.0],
                [e, -e, 0.0],
                [0.0, e, e],
            ],
            indices: vec![[0, 1, 2], [3, 4, 5]],
        };
        assert!(TriangleBlas::build(&mesh(MAX_COORDINATE)).is_ok());
        for e in [1e19f32, 1e30, f32::MAX] {
            match TriangleBlas::build(&mesh(e)) {
                Err(SceneError::CoordinateOutOfRange { what, index, value }) => {
                    assert_eq!((what, index, value), ("triangle", 1, -e));
                }
                other => panic!("{e:e}: {other:?}"),
            }
        }
        let boxes = [
            [0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
            [0.0, 0.0, 0.0, 2e19, 1.0, 1.0],
        ];
        assert!(matches!(
            AabbBlas::build(&boxes),
            Err(SceneError::CoordinateOutOfRange {
                what: "box",
                index: 1,
                ..
            })
        ));
        assert!(AabbBlas::build(&boxes[..1]).is_ok());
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

    /// `Tlas::enters_no_instance` gives the verdict of the walks' own instance box test
    /// (`PreparedInstance::entered`) ray for ray: on rays that start on the boxes' planes, run
    /// in them (zero and −0 direction components, NaN slab distances), graze their corners and
    /// end just before, at and after entering them or start just before, at and after leaving
    /// them, with masks that select one instance or none.
    #[test]
    fn few_instances_box_verdict_is_the_walks() {
        let mesh = stress::icosphere(1, 0.75, [0.25, -0.5, 0.125]);
        let blas = stress::opaque_blas(&mesh);
        let moved = |x: f32, y: f32| [[1.0, 0.0, 0.0, x], [0.0, 1.0, 0.0, y], [0.0, 0.0, 1.0, 0.0]];
        let tlas = Tlas::build(vec![
            stress::instance(IDENTITY, 0x01, &blas),
            stress::instance(moved(2.5, 0.0), 0x02, &blas),
            stress::instance(moved(0.0, -3.0), 0x06, &blas),
        ]);
        let boxes: Vec<(Vec3A, Vec3A)> = tlas.instances.iter().filter_map(|i| i.bounds).collect();
        assert_eq!(boxes.len(), 3);
        let mut rng = stress::Rng::new(7);
        let mut pick = |n: usize| (rng.next_u64() % n as u64) as usize;
        let (mut none, mut some) = (0, 0);
        for n in 0..40_000 {
            let (lo, hi) = boxes[pick(3)];
            // A corner, or a point on a face or edge of the box.
            let corner = |k: usize| {
                Vec3A::new(
                    if k & 1 == 0 { lo.x } else { hi.x },
                    if k & 2 == 0 { lo.y } else { hi.y },
                    if k & 4 == 0 { lo.z } else { hi.z },
                )
            };
            let (a, b) = (corner(pick(8)), corner(pick(8)));
            let f = [0.0, 0.5, 1.0, 0.25][pick(4)];
            let target = a + (b - a) * f;
            let mut origin = target + Vec3A::new(3.0, -2.0, 1.5) * [0.0, 1.0, -1.0, 0.5][pick(4)];
            let mut dir = target - origin;
            // Axes along the box's planes: zero (or −0) components, origins on the plane.
            for axis in 0..3 {
                match pick(6) {
                    0 => dir[axis] = 0.0,
                    1 => dir[axis] = -0.0,
                    2 => {
                        dir[axis] = 0.0;
                        origin[axis] = if pick(2) == 0 { lo[axis] } else { hi[axis] };
                    }
                    _ => {}
                }
            }
            if dir == Vec3A::ZERO {
                dir = Vec3A::X;
            }
            // Extents that end before, at, or past the entry.
            let entry = BoxRay::new(origin, dir + Vec3A::ZERO).slab(lo, hi, 0.0, f32::INFINITY);
            let tmax = match (pick(4), entry) {
                (0, Some(t)) => t,
                (1, Some(t)) => t * (1.0 - f32::EPSILON),
                (2, Some(t)) => t * (1.0 - 4.0 * f32::EPSILON),
                _ => f32::INFINITY,
            };
            // Extents that start before, at, or past the exit.
            let exit = (0..3)
                .filter(|&a| dir[a] != 0.0)
                .map(|a| {
                    let far = if dir[a] < 0.0 { lo[a] } else { hi[a] };
                    (far - origin[a]) / dir[a]
                })
                .fold(f32::INFINITY, f32::min);
            let tmin = match pick(5) {
                0 if exit.is_finite() && exit > 0.0 => exit,
                1 if exit.is_finite() && exit > 0.0 => exit * (1.0 + f32::EPSILON),
                2 if exit.is_finite() && exit > 0.0 => exit * (1.0 + 4.0 * f32::EPSILON),
                _ => 0.0,
            };
            let tmax = if tmin > 0.0 { f32::INFINITY } else { tmax };
            let ray = RayInput {
                origin: origin.to_array(),
                direction: dir.to_array(),
                tmin,
                tmax,
            };
            if !ray.is_valid() {
                continue;
            }
            let mask = [0xFF, 0x01, 0x02, 0x04, 0x08, 0x100][pick(6)];
            let world = BoxRay::new(origin, dir);
            let want = tlas
                .instances
                .iter()
                .all(|i| i.entered(&world, &ray, mask, ray.tmax).is_none());
            assert_eq!(
                tlas.enters_no_instance(&ray, mask),
                want,
                "ray {n}, mask {mask:#x}: {ray:?}"
            );
            if want {
                none += 1;
            } else {
                some += 1;
            }
        }
        assert!(none > 5_000 && some > 5_000, "{none} / {some}");
    }
}
