//! Conservative traversal of obvhs's compressed wide BVH (CWBVH) nodes.
//!
//! obvhs builds the tree; this module walks it, because obvhs's own walk is built for speed over
//! robustness: it clamps every box entry to `t ≥ 1e-4` and ignores the ray's `TMin`, replaces
//! small direction components by ±2^23, and has no rounding slack. Here a child box is entered
//! whenever the exact box meets the exact segment `[tmin, tmax]` (Ize 2013, "Robust BVH Ray
//! Traversal"), so the triangle test alone decides hits:
//! - reciprocals are real (`1/±0 = ±∞`), and a `NaN` from `0·∞` (the ray in a slab's plane)
//!   leaves the bound unconstrained (`minps`/`maxps` return the operand that is not `NaN`);
//! - the ray origin is moved into the node's quantized grid once per node, and its rounding
//!   error, with a margin for the quantized planes' own rounding in obvhs's builder, widens the
//!   slab on both sides;
//! - the far distance is scaled by `1 + 2γ₃` for the rounding of the subtraction, the
//!   product and the reciprocal.

use glam::{UVec2, Vec3A};
use obvhs::cwbvh::node::CwBvhNode;
use obvhs::cwbvh::{firstbithigh, CwBvh};
use std::cell::Cell;
use std::mem::MaybeUninit;

/// What walks did, for heatmaps: BVH nodes whose children were tested, triangle tests and box
/// tests of procedural primitives. Walks count only when given one (a second compiled copy of
/// the walk), so rays that nobody counts pay nothing.
#[derive(Debug, Default)]
pub struct WalkCounter {
    nodes: Cell<u64>,
    triangles: Cell<u64>,
    boxes: Cell<u64>,
}

impl WalkCounter {
    /// Nodes whose children were tested.
    pub fn nodes(&self) -> u64 {
        self.nodes.get()
    }

    /// Ray-triangle tests.
    pub fn triangles(&self) -> u64 {
        self.triangles.get()
    }

    /// Ray-box tests of procedural primitives.
    pub fn boxes(&self) -> u64 {
        self.boxes.get()
    }
}

/// Where a walk counts its work: nowhere (`()`) or a [`WalkCounter`].
pub(crate) trait Count {
    fn node(&self);
    fn triangle(&self);
    fn aabb(&self);
}

impl Count for () {
    #[inline(always)]
    fn node(&self) {}
    #[inline(always)]
    fn triangle(&self) {}
    #[inline(always)]
    fn aabb(&self) {}
}

impl Count for WalkCounter {
    #[inline(always)]
    fn node(&self) {
        self.nodes.set(self.nodes.get() + 1);
    }
    #[inline(always)]
    fn triangle(&self) {
        self.triangles.set(self.triangles.get() + 1);
    }
    #[inline(always)]
    fn aabb(&self) {
        self.boxes.set(self.boxes.get() + 1);
    }
}

/// γₙ = n·u / (1 − n·u) for f32 (u = 2^-24).
const fn gamma(n: f32) -> f32 {
    let u = f32::EPSILON * 0.5;
    n * u / (1.0 - n * u)
}

/// Far distances grow by this factor (Ize 2013: 1 + 2γ₃ for the subtraction, the product and
/// the reciprocal; γ₄ here, as the factor is folded into the per-node scale, one more rounding).
pub(crate) const FAR_SCALE: f32 = 1.0 + 2.0 * gamma(4.0);

/// Slack in quantization units for the builder's rounding of `(bound − p) / e` (at most a few
/// ulps of 255) and our rounding of the local origin, relative to its magnitude.
const GRID_SLACK: f32 = 1.0 / 4096.0;
const ORIGIN_SLACK: f32 = 4.0 * f32::EPSILON;

/// A ray prepared for box tests.
#[derive(Clone, Copy, Debug)]
pub struct BoxRay {
    /// Origin.
    pub origin: Vec3A,
    /// Component-wise `1 / direction` (±∞ for zero components, which are +0 here).
    pub inv: Vec3A,
    /// obvhs's child-order code for the ray's octant.
    oct_inv4: u32,
    neg: [bool; 3],
    /// −1 where the direction is negative, else +1.
    sign: Vec3A,
}

impl BoxRay {
    /// Prepares a ray; `-0.0` direction components count as `+0.0`.
    pub fn new(origin: Vec3A, dir: Vec3A) -> BoxRay {
        let dir = dir + Vec3A::ZERO;
        let neg = [dir.x < 0.0, dir.y < 0.0, dir.z < 0.0];
        let oct_inv4 = (if neg[0] { 0 } else { 0x0404_0404 })
            | (if neg[1] { 0 } else { 0x0202_0202 })
            | (if neg[2] { 0 } else { 0x0101_0101 });
        BoxRay {
            origin,
            inv: Vec3A::ONE / dir,
            oct_inv4,
            neg,
            sign: Vec3A::new(
                if neg[0] { -1.0 } else { 1.0 },
                if neg[1] { -1.0 } else { 1.0 },
                if neg[2] { -1.0 } else { 1.0 },
            ),
        }
    }

    /// Where the segment `[tmin, tmax]` meets the box `[lo, hi]` (inclusive and conservative),
    /// as the entry distance.
    pub fn slab(&self, lo: Vec3A, hi: Vec3A, tmin: f32, tmax: f32) -> Option<f32> {
        let mut t0 = tmin;
        // A box entered just before `tmax` may compute its entry a few ulps later.
        let mut t1 = tmax * FAR_SCALE;
        for a in 0..3 {
            let (n, f) = if self.neg[a] {
                (hi[a], lo[a])
            } else {
                (lo[a], hi[a])
            };
            let tn = (n - self.origin[a]) * self.inv[a];
            let tf = (f - self.origin[a]) * self.inv[a] * FAR_SCALE;
            // `f32::max`/`min` drop a NaN operand: the ray lies in the slab's plane.
            t0 = t0.max(tn);
            t1 = t1.min(tf);
        }
        (t0 <= t1).then_some(t0)
    }
}

/// The per-node transform of the ray into the node's quantized grid: a child slab `[q_lo,
/// q_hi]` (in units of `e` from `p`) is crossed at `(q − o_local) · e / d`.
struct NodeRay {
    /// `e / d` per axis (exact scaling of the reciprocal by a power of two), and the same
    /// scaled by [`FAR_SCALE`] for far planes.
    scale: Vec3A,
    scale_far: Vec3A,
    /// The local origin, widened by its error, for the near plane and the far plane.
    o_near: Vec3A,
    o_far: Vec3A,
}

impl NodeRay {
    #[inline(always)]
    fn new(node: &CwBvhNode, ray: &BoxRay) -> NodeRay {
        let (e, rcp_e) = node_scales(node);
        let local = (ray.origin - Vec3A::from(node.p)) * rcp_e;
        let slack = Vec3A::splat(GRID_SLACK) + local.abs() * ORIGIN_SLACK;
        let scale = e * ray.inv;
        // For d > 0 the near plane is q_lo, reached later when the origin is larger: widen by
        // moving the origin up for the near plane and down for the far one; mirrored for d < 0
        // (`sign` is ±1 per axis).
        NodeRay {
            scale,
            scale_far: scale * FAR_SCALE,
            o_near: local + ray.sign * slack,
            o_far: local - ray.sign * slack,
        }
    }
}

/// The node's grid step `e` per axis and `1/e`: powers of two from the stored exponent bytes
/// (`1/e` has the negated exponent, exact; the builder keeps the bytes well inside 1..=253).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn node_scales(node: &CwBvhNode) -> (Vec3A, Vec3A) {
    use std::arch::x86_64::*;
    // SAFETY: SSE2 is part of the x86_64 baseline; only registers are touched.
    unsafe {
        let w = u32::from_le_bytes([node.e[0], node.e[1], node.e[2], 127]);
        let z = _mm_setzero_si128();
        let x = _mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(w as i32), z), z);
        let e = _mm_castsi128_ps(_mm_slli_epi32(x, 23));
        let rcp = _mm_castsi128_ps(_mm_slli_epi32(_mm_sub_epi32(_mm_set1_epi32(254), x), 23));
        (Vec3A::from(e), Vec3A::from(rcp))
    }
}

#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
fn node_scales(node: &CwBvhNode) -> (Vec3A, Vec3A) {
    let rcp = |b: u8| f32::from_bits((254 - b as u32) << 23);
    (
        node.compute_extent(),
        Vec3A::new(rcp(node.e[0]), rcp(node.e[1]), rcp(node.e[2])),
    )
}

/// The hit mask of a node's children in obvhs's encoding (bits 24..32: internal children by
/// traversal priority; bits 0..24: leaf primitives).
#[inline(always)]
pub(crate) fn intersect_node(node: &CwBvhNode, ray: &BoxRay, tmin: f32, tmax: f32) -> u32 {
    #[cfg(target_arch = "x86_64")]
    {
        intersect_node_sse(node, ray, tmin, tmax)
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        intersect_node_scalar(node, ray, tmin, tmax)
    }
}

/// Which children (bit i = slot i) the ray segment enters.
#[cfg(any(test, not(target_arch = "x86_64")))]
#[inline(always)]
fn child_mask_scalar(node: &CwBvhNode, ray: &BoxRay, tmin: f32, tmax: f32) -> u8 {
    let nr = NodeRay::new(node, ray);
    let planes = [
        (&node.child_min_x, &node.child_max_x),
        (&node.child_min_y, &node.child_max_y),
        (&node.child_min_z, &node.child_max_z),
    ];
    let mut mask = 0u8;
    for child in 0..8 {
        let mut t0 = tmin;
        let mut t1 = tmax * FAR_SCALE;
        for (a, (lo, hi)) in planes.iter().enumerate() {
            let (qn, qf) = if ray.neg[a] {
                (hi[child], lo[child])
            } else {
                (lo[child], hi[child])
            };
            let tn = (qn as f32 - nr.o_near[a]) * nr.scale[a];
            let tf = (qf as f32 - nr.o_far[a]) * nr.scale_far[a];
            t0 = t0.max(tn);
            t1 = t1.min(tf);
        }
        if t0 <= t1 {
            mask |= 1 << child;
        }
    }
    mask
}

#[cfg(any(test, not(target_arch = "x86_64")))]
fn intersect_node_scalar(node: &CwBvhNode, ray: &BoxRay, tmin: f32, tmax: f32) -> u32 {
    hit_bits(node, ray, child_mask_scalar(node, ray, tmin, tmax))
}

#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn child_mask_sse(node: &CwBvhNode, ray: &BoxRay, tmin: f32, tmax: f32) -> u8 {
    use std::arch::x86_64::*;
    let nr = NodeRay::new(node, ray);
    // SAFETY: SSE2 is part of the x86_64 baseline; the loads read 4 of the 8 bytes of each
    // plane array at offsets 0 and 4.
    unsafe {
        // Four plane bytes → four floats: one 32-bit load, zero-extended twice.
        let zero = _mm_setzero_si128();
        let q = |v: &[u8; 8], i: usize| {
            let w = u32::from_le_bytes([v[i * 4], v[i * 4 + 1], v[i * 4 + 2], v[i * 4 + 3]]);
            let b = _mm_cvtsi32_si128(w as i32);
            _mm_cvtepi32_ps(_mm_unpacklo_epi16(_mm_unpacklo_epi8(b, zero), zero))
        };
        let planes = [
            (&node.child_min_x, &node.child_max_x),
            (&node.child_min_y, &node.child_max_y),
            (&node.child_min_z, &node.child_max_z),
        ];
        let mut mask = 0u8;
        for i in 0..2 {
            let mut t0 = _mm_set1_ps(tmin);
            let mut t1 = _mm_set1_ps(tmax * FAR_SCALE);
            for (a, (lo, hi)) in planes.iter().enumerate() {
                let (qn, qf) = if ray.neg[a] {
                    (q(hi, i), q(lo, i))
                } else {
                    (q(lo, i), q(hi, i))
                };
                let tn = _mm_mul_ps(
                    _mm_sub_ps(qn, _mm_set1_ps(nr.o_near[a])),
                    _mm_set1_ps(nr.scale[a]),
                );
                let tf = _mm_mul_ps(
                    _mm_sub_ps(qf, _mm_set1_ps(nr.o_far[a])),
                    _mm_set1_ps(nr.scale_far[a]),
                );
                // maxps/minps return the second operand when either is NaN: the running bound.
                t0 = _mm_max_ps(tn, t0);
                t1 = _mm_min_ps(tf, t1);
            }
            mask |= (_mm_movemask_ps(_mm_cmple_ps(t0, t1)) as u8) << (i * 4);
        }
        mask
    }
}

#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn intersect_node_sse(node: &CwBvhNode, ray: &BoxRay, tmin: f32, tmax: f32) -> u32 {
    hit_bits(node, ray, child_mask_sse(node, ray, tmin, tmax))
}

/// [`child_mask_sse`] on all 8 children at once: the same operations lane for lane (no fused
/// multiply-add), so the same mask bit for bit.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
fn child_mask_avx2(node: &CwBvhNode, ray: &BoxRay, tmin: f32, tmax: f32) -> u8 {
    use std::arch::x86_64::*;
    let nr = NodeRay::new(node, ray);
    // Eight plane bytes → eight floats.
    let q = |v: &[u8; 8]| {
        let b = _mm_cvtsi64_si128(i64::from_le_bytes(*v));
        _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(b))
    };
    let planes = [
        (&node.child_min_x, &node.child_max_x),
        (&node.child_min_y, &node.child_max_y),
        (&node.child_min_z, &node.child_max_z),
    ];
    let mut t0 = _mm256_set1_ps(tmin);
    let mut t1 = _mm256_set1_ps(tmax * FAR_SCALE);
    for (a, (lo, hi)) in planes.iter().enumerate() {
        let (qn, qf) = if ray.neg[a] {
            (q(hi), q(lo))
        } else {
            (q(lo), q(hi))
        };
        let tn = _mm256_mul_ps(
            _mm256_sub_ps(qn, _mm256_set1_ps(nr.o_near[a])),
            _mm256_set1_ps(nr.scale[a]),
        );
        let tf = _mm256_mul_ps(
            _mm256_sub_ps(qf, _mm256_set1_ps(nr.o_far[a])),
            _mm256_set1_ps(nr.scale_far[a]),
        );
        // As in SSE: max/min return the second operand when either is NaN.
        t0 = _mm256_max_ps(tn, t0);
        t1 = _mm256_min_ps(tf, t1);
    }
    // `_CMP_LE_OS` is `cmpleps`'s predicate.
    _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OS>(t0, t1)) as u8
}

/// obvhs's hit-mask encoding of the children in `mask`.
#[inline(always)]
fn hit_bits(node: &CwBvhNode, ray: &BoxRay, mask: u8) -> u32 {
    let (child_bits8, bit_index8) = node.get_child_and_index_bits(ray.oct_inv4);
    let mut hit = 0u32;
    let mut m = mask;
    while m != 0 {
        let child = m.trailing_zeros() as usize;
        m &= m - 1;
        let bits = ((child_bits8 >> (child * 8)) as u32) & 0xFF;
        let index = ((bit_index8 >> (child * 8)) as u32) & 0xFF;
        hit |= bits << index;
    }
    hit
}

/// A traversal stack: in a caller's array for the depths real trees have, spilling to the heap
/// beyond. The array is a local of its own and left uninitialised: as a field beside `len`,
/// LLVM merged the two into a 264-byte memset per ray.
struct Stack<'a> {
    inline: &'a mut [MaybeUninit<UVec2>; STACK_INLINE],
    len: usize,
    spill: Vec<UVec2>,
}

const STACK_INLINE: usize = 32;

impl<'a> Stack<'a> {
    #[inline(always)]
    fn new(inline: &'a mut [MaybeUninit<UVec2>; STACK_INLINE]) -> Stack<'a> {
        Stack {
            inline,
            len: 0,
            spill: Vec::new(),
        }
    }

    #[inline(always)]
    fn push(&mut self, v: UVec2) {
        if self.len < STACK_INLINE {
            self.inline[self.len].write(v);
            self.len += 1;
        } else {
            self.spill.push(v);
        }
    }

    #[inline(always)]
    fn pop(&mut self) -> Option<UVec2> {
        if self.len == 0 {
            return None;
        }
        // The heap part is only used once the inline part is full.
        if self.len == STACK_INLINE {
            if let Some(v) = self.spill.pop() {
                return Some(v);
            }
        }
        self.len -= 1;
        // SAFETY: entries below `len` were written by `push`.
        Some(unsafe { self.inline[self.len].assume_init() })
    }
}

/// Visits every primitive (an index into `bvh.primitive_indices`) in a leaf whose box the
/// segment `[tmin, tmax]` enters, nearest-first by octant order, as obvhs orders children.
/// `visit` returns the new `tmax` (boxes beyond it are skipped), or `None` to stop.
///
/// Where the CPU has AVX2 (checked at run time), the walk and `visit` are compiled a second
/// time with it, and each node's 8 children are tested in one 8-lane pass instead of two
/// 4-lane ones; the masks are the same bit for bit, so the walk is too.
#[inline(always)]
pub(crate) fn traverse(
    bvh: &CwBvh,
    ray: &BoxRay,
    tmin: f32,
    tmax: f32,
    count: &impl Count,
    visit: impl FnMut(u32, f32) -> Option<f32>,
) {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2.
        unsafe { walk_avx2(bvh, ray, tmin, tmax, count, visit) };
        return;
    }
    walk::<false>(bvh, ray, tmin, tmax, count, visit)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn walk_avx2(
    bvh: &CwBvh,
    ray: &BoxRay,
    tmin: f32,
    tmax: f32,
    count: &impl Count,
    visit: impl FnMut(u32, f32) -> Option<f32>,
) {
    walk::<true>(bvh, ray, tmin, tmax, count, visit)
}

/// The walk of [`traverse`]; `WIDE`: the node test is [`child_mask_avx2`] (only called from a
/// function compiled with AVX2).
#[inline(always)]
fn walk<const WIDE: bool>(
    bvh: &CwBvh,
    ray: &BoxRay,
    tmin: f32,
    mut tmax: f32,
    count: &impl Count,
    mut visit: impl FnMut(u32, f32) -> Option<f32>,
) {
    if bvh.nodes.is_empty() {
        return;
    }
    let mut buf = [MaybeUninit::uninit(); STACK_INLINE];
    let mut stack = Stack::new(&mut buf);
    // The root is "child 0 of a virtual node" (obvhs's convention: bit 31 set, base 0).
    let mut current = UVec2::new(0, 0x8000_0000);
    let mut prims = UVec2::ZERO;
    loop {
        while prims.y != 0 {
            let local = firstbithigh(prims.y);
            prims.y &= !(1u32 << local);
            match visit(prims.x + local, tmax) {
                Some(t) => tmax = t,
                None => return,
            }
        }
        if current.y & 0xff00_0000 != 0 {
            let hits = current.y;
            let offset = firstbithigh(hits);
            current.y &= !(1u32 << offset);
            if current.y & 0xff00_0000 != 0 {
                stack.push(current);
            }
            let slot = (offset - 24) ^ (ray.oct_inv4 & 0xff);
            let relative = (hits & !(0xffff_ffffu32 << slot)).count_ones();
            let node = &bvh.nodes[(current.x + relative) as usize];
            count.node();
            #[cfg(target_arch = "x86_64")]
            let mask = if WIDE {
                // SAFETY: `WIDE` walks run only inside `walk_avx2`.
                hit_bits(node, ray, unsafe { child_mask_avx2(node, ray, tmin, tmax) })
            } else {
                intersect_node(node, ray, tmin, tmax)
            };
            #[cfg(not(target_arch = "x86_64"))]
            let mask = intersect_node(node, ray, tmin, tmax);
            current = UVec2::new(
                node.child_base_idx,
                (mask & 0xff00_0000) | node.imask as u32,
            );
            prims = UVec2::new(node.primitive_base_idx, mask & 0x00ff_ffff);
        } else {
            current = UVec2::ZERO;
        }
        if prims.y == 0 && current.y & 0xff00_0000 == 0 {
            match stack.pop() {
                Some(g) => current = g,
                None => return,
            }
        }
    }
}

/// Up to 8 rays of one octant walked together ([`traverse_packet8`]), lanes across rays: each
/// lane what [`BoxRay::new`] makes of its ray.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, Debug)]
pub(crate) struct Packet8 {
    /// The lanes' origins, axis by axis.
    pub(crate) origin: [[f32; 8]; 3],
    inv: [[f32; 8]; 3],
    tmin: [f32; 8],
    /// Lanes holding a ray.
    pub(crate) lanes: u8,
    oct_inv4: u32,
    neg: [bool; 3],
    sign: [f32; 3],
    /// For lanes sharing one origin: per axis the least and greatest reciprocal, and the least
    /// `tmin`, which bound every lane's box distances at once ([`traverse_packet8`]).
    frustum: Option<Frustum>,
}

/// The bounds of a packet's lanes that a whole node's children are tested against first.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, Debug)]
struct Frustum {
    inv_lo: [f32; 3],
    inv_hi: [f32; 3],
    tmin_lo: f32,
}

/// [`Frustum`] broadcast to vectors.
#[cfg(target_arch = "x86_64")]
struct FrustumLanes {
    inv_lo: [std::arch::x86_64::__m256; 3],
    inv_hi: [std::arch::x86_64::__m256; 3],
    tmin_lo: std::arch::x86_64::__m256,
}

#[cfg(target_arch = "x86_64")]
impl Packet8 {
    /// The packet of `rays`, made as lanes (the operations of [`BoxRay::new`], a vector division
    /// per axis); `None` when they do not share an octant (the walk orders children by it), or
    /// there are none, or more than 8. Lanes past the rays repeat the last one, outside the
    /// packet's lanes.
    ///
    /// # Safety
    /// The CPU must have AVX2.
    #[target_feature(enable = "avx2")]
    pub(crate) unsafe fn from_rays(rays: &[crate::RayInput]) -> Option<Packet8> {
        use std::arch::x86_64::*;
        let n = rays.len();
        if n == 0 || n > 8 {
            return None;
        }
        let all = (1u32 << n) - 1;
        let lane = |k: usize| &rays[k.min(n - 1)];
        let mut p = Packet8 {
            origin: [[0.0; 8]; 3],
            inv: [[0.0; 8]; 3],
            tmin: std::array::from_fn(|k| lane(k).tmin),
            lanes: all as u8,
            oct_inv4: 0,
            neg: [false; 3],
            sign: [1.0; 3],
            frustum: None,
        };
        // The frustum's bounds (see `traverse_packet8`) hold only where every lane has the
        // same finite origin, finite reciprocals and a finite `tmin`: the primary rays of a
        // pinhole camera.
        let abs = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fff_ffff));
        let inf = _mm256_set1_ps(f32::INFINITY);
        let finite = |v: __m256| {
            _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LT_OQ>(_mm256_and_ps(v, abs), inf)) == 0xff
        };
        // SAFETY: a whole array of 8.
        let mut shared = finite(unsafe { _mm256_loadu_ps(p.tmin.as_ptr()) });
        for a in 0..3 {
            p.origin[a] = std::array::from_fn(|k| lane(k).origin[a]);
            let d: [f32; 8] = std::array::from_fn(|k| lane(k).direction[a]);
            // As `BoxRay::new`: −0 counts as +0.
            // SAFETY (loads and stores): whole arrays of 8.
            let d = unsafe { _mm256_add_ps(_mm256_loadu_ps(d.as_ptr()), _mm256_setzero_ps()) };
            let neg = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LT_OQ>(d, _mm256_setzero_ps()))
                as u32
                & all;
            if neg != 0 && neg != all {
                return None;
            }
            p.neg[a] = neg != 0;
            p.sign[a] = if p.neg[a] { -1.0 } else { 1.0 };
            let inv = _mm256_div_ps(_mm256_set1_ps(1.0), d);
            unsafe { _mm256_storeu_ps(p.inv[a].as_mut_ptr(), inv) };
            let o = unsafe { _mm256_loadu_ps(p.origin[a].as_ptr()) };
            let o0 = _mm256_castps_si256(_mm256_broadcastss_ps(_mm256_castps256_ps128(o)));
            let same = _mm256_cmpeq_epi32(_mm256_castps_si256(o), o0);
            shared &= _mm256_movemask_epi8(same) == -1 && finite(o) && finite(inv);
        }
        p.oct_inv4 = (if p.neg[0] { 0 } else { 0x0404_0404 })
            | (if p.neg[1] { 0 } else { 0x0202_0202 })
            | (if p.neg[2] { 0 } else { 0x0101_0101 });
        if shared {
            // SAFETY (loads): whole arrays of 8.
            let ld = |v: &[f32; 8]| unsafe { _mm256_loadu_ps(v.as_ptr()) };
            p.frustum = Some(Frustum {
                inv_lo: p.inv.map(|v| horizontal(ld(&v), |x, y| _mm_min_ps(x, y))),
                inv_hi: p.inv.map(|v| horizontal(ld(&v), |x, y| _mm_max_ps(x, y))),
                tmin_lo: horizontal(ld(&p.tmin), |x, y| _mm_min_ps(x, y)),
            });
        }
        Some(p)
    }

    /// The packet with only the lanes whose segment `[tmin, tmax]` (`rays[k].tmax`) meets the
    /// box `[lo, hi]`: [`BoxRay::slab`], lane by lane.
    ///
    /// # Safety
    /// The CPU must have AVX2.
    #[target_feature(enable = "avx2")]
    pub(crate) unsafe fn entering(
        &self,
        lo: Vec3A,
        hi: Vec3A,
        rays: &[crate::RayInput],
    ) -> Packet8 {
        use std::arch::x86_64::*;
        let n = rays.len();
        let tmax: [f32; 8] = std::array::from_fn(|k| rays[k.min(n.saturating_sub(1))].tmax);
        // SAFETY (loads): whole arrays of 8.
        let ld = |v: &[f32; 8]| unsafe { _mm256_loadu_ps(v.as_ptr()) };
        let mut t0 = ld(&self.tmin);
        let mut t1 = _mm256_mul_ps(ld(&tmax), _mm256_set1_ps(FAR_SCALE));
        for a in 0..3 {
            let (n, f) = if self.neg[a] {
                (hi[a], lo[a])
            } else {
                (lo[a], hi[a])
            };
            let o = ld(&self.origin[a]);
            let inv = ld(&self.inv[a]);
            let tn = _mm256_mul_ps(_mm256_sub_ps(_mm256_set1_ps(n), o), inv);
            let tf = _mm256_mul_ps(
                _mm256_mul_ps(_mm256_sub_ps(_mm256_set1_ps(f), o), inv),
                _mm256_set1_ps(FAR_SCALE),
            );
            // `f32::max`/`min` keep the running bound when the plane's distance is NaN (the
            // ray lies in the plane); `maxps`/`minps` return their second operand then.
            t0 = _mm256_max_ps(tn, t0);
            t1 = _mm256_min_ps(tf, t1);
        }
        let enter = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OS>(t0, t1)) as u8;
        Packet8 {
            lanes: self.lanes & enter,
            ..*self
        }
    }
}

/// `op` (a lane-wise min or max) over the 8 lanes of `v`.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn horizontal(
    v: std::arch::x86_64::__m256,
    op: impl Fn(std::arch::x86_64::__m128, std::arch::x86_64::__m128) -> std::arch::x86_64::__m128,
) -> f32 {
    use std::arch::x86_64::*;
    // SAFETY: AVX is there wherever packets are made (AVX2); only registers are touched.
    unsafe {
        let m = op(_mm256_castps256_ps128(v), _mm256_extractf128_ps::<1>(v));
        let m = op(m, _mm_movehl_ps(m, m));
        _mm_cvtss_f32(op(m, _mm_shuffle_ps::<1>(m, m)))
    }
}

/// [`traverse`] for a packet: every lane visits exactly the primitives, in exactly the order and
/// with exactly the extents, that its own walk would (a child is walked with the lanes whose
/// ray entered its box, so each lane's sequence is its own depth-first order), but each node is
/// fetched and decoded once for the lanes and its children tested for all 8 lanes at once.
/// `visit(lanes, primitive, tmax)` tests the primitive for the lanes in the mask `lanes`
/// (each lane's test independent of the others', as its own walk would make it), shrinks their
/// `tmax` and returns the lanes whose search it ended; `touch(primitive)` is called first for each
/// primitive of a node that some lane may visit (to start loading it).
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
pub(crate) unsafe fn traverse_packet8(
    bvh: &CwBvh,
    p: &Packet8,
    tmax: &mut [f32; 8],
    touch: impl Fn(u32),
    mut visit: impl FnMut(u8, u32, &mut [f32; 8]) -> u8,
) {
    use std::arch::x86_64::*;
    if bvh.nodes.is_empty() {
        return;
    }
    let load = |v: &[f32; 8]| _mm256_loadu_ps(v.as_ptr());
    let o = [load(&p.origin[0]), load(&p.origin[1]), load(&p.origin[2])];
    let inv = [load(&p.inv[0]), load(&p.inv[1]), load(&p.inv[2])];
    let tmin = load(&p.tmin);
    let mut active = p.lanes;
    // A lane whose extent is NaN never enters a box; the bounds below must not see one.
    let bounds = p
        .frustum
        .filter(|_| tmax.iter().all(|t| !t.is_nan()))
        .map(|f| FrustumLanes {
            inv_lo: f.inv_lo.map(|x| _mm256_set1_ps(x)),
            inv_hi: f.inv_hi.map(|x| _mm256_set1_ps(x)),
            tmin_lo: _mm256_set1_ps(f.tmin_lo),
        });
    // (node, lanes) pairs; a node's children are pushed lowest priority first. In an array for
    // the depths real trees have (no allocation per packet), spilling to the heap beyond; left
    // uninitialised (zeroing its 1 KiB was a memset per packet).
    let mut inline = [MaybeUninit::<(u32, u8)>::uninit(); 128];
    let mut len = 0usize;
    let mut spill: Vec<(u32, u8)> = Vec::new();
    #[inline(always)]
    fn push(
        e: (u32, u8),
        inline: &mut [MaybeUninit<(u32, u8)>; 128],
        len: &mut usize,
        spill: &mut Vec<(u32, u8)>,
    ) {
        if *len < inline.len() {
            inline[*len] = MaybeUninit::new(e);
            *len += 1;
        } else {
            spill.push(e);
        }
    }
    push((0, active), &mut inline, &mut len, &mut spill);
    loop {
        // The heap part is only used once the array is full.
        let (index, lanes) = match spill.pop() {
            Some(e) => e,
            None if len > 0 => {
                len -= 1;
                // SAFETY: entries below `len` were written by `push`.
                unsafe { inline[len].assume_init() }
            }
            None => break,
        };
        let lanes = lanes & active;
        if lanes == 0 {
            continue;
        }
        let node = &bvh.nodes[index as usize];
        // NodeRay::new, lane by lane.
        let (e, rcp_e) = node_scales(node);
        let pn = Vec3A::from(node.p);
        let mut scale = [_mm256_setzero_ps(); 3];
        let mut scale_far = [_mm256_setzero_ps(); 3];
        let mut o_near = [_mm256_setzero_ps(); 3];
        let mut o_far = [_mm256_setzero_ps(); 3];
        let abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fff_ffff));
        let e8 = [
            _mm256_set1_ps(e.x),
            _mm256_set1_ps(e.y),
            _mm256_set1_ps(e.z),
        ];
        for a in 0..3 {
            let local = _mm256_mul_ps(
                _mm256_sub_ps(o[a], _mm256_set1_ps(pn[a])),
                _mm256_set1_ps(rcp_e[a]),
            );
            let slack = _mm256_add_ps(
                _mm256_set1_ps(GRID_SLACK),
                _mm256_mul_ps(_mm256_and_ps(local, abs_mask), _mm256_set1_ps(ORIGIN_SLACK)),
            );
            scale[a] = _mm256_mul_ps(e8[a], inv[a]);
            scale_far[a] = _mm256_mul_ps(scale[a], _mm256_set1_ps(FAR_SCALE));
            let signed = _mm256_mul_ps(_mm256_set1_ps(p.sign[a]), slack);
            o_near[a] = _mm256_add_ps(local, signed);
            o_far[a] = _mm256_sub_ps(local, signed);
        }
        let tmax_far = _mm256_mul_ps(_mm256_loadu_ps(tmax.as_ptr()), _mm256_set1_ps(FAR_SCALE));
        // The children's quantized planes as floats, near and far by the packet's octant: 6
        // vector conversions per node instead of 6 scalar ones (and 3 swaps) per child.
        let planes = [
            (&node.child_min_x, &node.child_max_x),
            (&node.child_min_y, &node.child_max_y),
            (&node.child_min_z, &node.child_max_z),
        ];
        let mut q_near = [[0.0f32; 8]; 3];
        let mut q_far = [[0.0f32; 8]; 3];
        let mut qn8 = [_mm256_setzero_ps(); 3];
        let mut qf8 = [_mm256_setzero_ps(); 3];
        for (a, (lo, hi)) in planes.iter().enumerate() {
            let q = |v: &[u8; 8]| {
                _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_cvtsi64_si128(i64::from_le_bytes(
                    *v,
                ))))
            };
            let (n, f) = if p.neg[a] { (hi, lo) } else { (lo, hi) };
            (qn8[a], qf8[a]) = (q(n), q(f));
            _mm256_storeu_ps(q_near[a].as_mut_ptr(), qn8[a]);
            _mm256_storeu_ps(q_far[a].as_mut_ptr(), qf8[a]);
        }
        // Children that no lane's ray can enter, all 8 in one test. With one origin every lane's
        // distance to a plane is `(q − o) · scale` with the same `q − o`; rounding is monotonic,
        // so the products with the least and greatest `scale` (`e` times the least and greatest
        // reciprocal, `e ≥ 0`) bound every lane's, and a child whose greatest
        // entry bound exceeds its least exit bound is missed by all of them. Made only of finite
        // values, the bounds have no NaN (the lane test's `0·∞` cases keep the frustum off).
        let mut culled = 0u8;
        if let Some(f) = &bounds {
            let mut t0 = f.tmin_lo;
            // The greatest exit bound of any lane, also those whose search ended.
            let mut t1 = _mm256_set1_ps(horizontal(tmax_far, |x, y| _mm_max_ps(x, y)));
            // Every lane of `o_near`, `o_far` is the same (one origin); what the bounds are
            // made of is summed, so that a NaN or ∞ among them turns `t0` to NaN below.
            let mut sum = _mm256_setzero_ps();
            for a in 0..3 {
                let (s_lo, s_hi) = (
                    _mm256_mul_ps(e8[a], f.inv_lo[a]),
                    _mm256_mul_ps(e8[a], f.inv_hi[a]),
                );
                let far = _mm256_set1_ps(FAR_SCALE);
                let (sf_lo, sf_hi) = (_mm256_mul_ps(s_lo, far), _mm256_mul_ps(s_hi, far));
                sum = _mm256_add_ps(
                    _mm256_add_ps(
                        _mm256_add_ps(sum, _mm256_add_ps(o_near[a], o_far[a])),
                        _mm256_add_ps(s_lo, s_hi),
                    ),
                    _mm256_add_ps(sf_lo, sf_hi),
                );
                let xn = _mm256_sub_ps(qn8[a], o_near[a]);
                let xf = _mm256_sub_ps(qf8[a], o_far[a]);
                t0 = _mm256_max_ps(
                    t0,
                    _mm256_min_ps(_mm256_mul_ps(xn, s_lo), _mm256_mul_ps(xn, s_hi)),
                );
                t1 = _mm256_min_ps(
                    t1,
                    _mm256_max_ps(_mm256_mul_ps(xf, sf_lo), _mm256_mul_ps(xf, sf_hi)),
                );
            }
            // `sum − sum` is 0 when the sum is finite, NaN otherwise (and then nothing is
            // culled: the ordered comparison is false).
            let t0 = _mm256_add_ps(t0, _mm256_sub_ps(sum, sum));
            culled = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_GT_OQ>(t0, t1)) as u8;
        }
        let (child_bits8, bit_index8) = node.get_child_and_index_bits(p.oct_inv4);
        let mut prim_lanes = [0u8; 24];
        let mut prims = 0u32;
        // Internal children as `bit << 8 | lanes` (bits are distinct, so sorting the keys sorts
        // by bit): one 16-byte store to clear.
        let mut inner = [0u16; 8];
        let mut n_inner = 0;
        // The children present (a nonzero byte of `child_bits8`) that no bound ruled out.
        let present = !(_mm_movemask_epi8(_mm_cmpeq_epi8(
            _mm_cvtsi64_si128(child_bits8 as i64),
            _mm_setzero_si128(),
        )) as u8);
        let mut todo = present & !culled;
        while todo != 0 {
            let child = todo.trailing_zeros() as usize;
            todo &= todo - 1;
            let bits = ((child_bits8 >> (child * 8)) as u32) & 0xFF;
            let mut t0 = tmin;
            let mut t1 = tmax_far;
            for a in 0..3 {
                // One child's planes, broadcast over the lanes.
                let (qn, qf) = (q_near[a][child], q_far[a][child]);
                let tn = _mm256_mul_ps(_mm256_sub_ps(_mm256_set1_ps(qn), o_near[a]), scale[a]);
                let tf = _mm256_mul_ps(_mm256_sub_ps(_mm256_set1_ps(qf), o_far[a]), scale_far[a]);
                t0 = _mm256_max_ps(tn, t0);
                t1 = _mm256_min_ps(tf, t1);
            }
            let hit = (_mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OS>(t0, t1)) as u8) & lanes;
            if hit == 0 {
                continue;
            }
            let idx = ((bit_index8 >> (child * 8)) as u32) & 0xFF;
            let enc = bits << idx;
            if enc & 0xff00_0000 != 0 {
                inner[n_inner] = ((idx as u16) << 8) | hit as u16;
                n_inner += 1;
            } else {
                let mut m = enc;
                while m != 0 {
                    let b = m.trailing_zeros();
                    m &= m - 1;
                    prim_lanes[b as usize] |= hit;
                }
                prims |= enc;
            }
        }
        // The primitives' data and the internal children's nodes start loading now, while the
        // primitives are tested (hints only).
        let mut m = prims;
        while m != 0 {
            let local = m.trailing_zeros();
            m &= m - 1;
            touch(node.primitive_base_idx + local);
        }
        // Internal children: the highest priority bit is walked first, so pushed last. Pushed
        // before the primitives are visited, which changes nothing: a pushed entry's lanes are
        // masked by `active` and its extents read from `tmax` when it is popped.
        inner[..n_inner].sort_unstable();
        for &key in &inner[..n_inner] {
            let (bit, hit) = ((key >> 8) as u32, key as u8);
            let slot = (bit - 24) ^ (p.oct_inv4 & 0xff);
            let relative = (node.imask as u32 & !(0xffff_ffffu32 << slot)).count_ones();
            let index = node.child_base_idx + relative;
            crate::prefetch::item(&bvh.nodes, index as usize);
            push((index, hit), &mut inline, &mut len, &mut spill);
        }
        // The node's leaf primitives, highest bit first (as `firstbithigh` takes them).
        while prims != 0 {
            let local = firstbithigh(prims);
            prims &= !(1u32 << local);
            let l = prim_lanes[local as usize] & active;
            if l != 0 {
                active &= !visit(l, node.primitive_base_idx + local, tmax);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use obvhs::aabb::Aabb;
    use obvhs::BvhBuildParams;

    /// With one origin, a packet's walk (which culls a node's children for all lanes at once by
    /// the frustum's bounds) visits, lane by lane, exactly what each lane's own walk visits, in
    /// the same order: on packets aimed around the corners of the nodes' child boxes, widened by
    /// the walk's slack, where the box tests are decided by rounding, with extents that shrink
    /// as boxes are visited and some short from the start.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn shared_origin_packets_visit_what_single_rays_visit() {
        if !std::is_x86_feature_detected!("avx2") {
            eprintln!("skipped: the packet walk needs AVX2");
            return;
        }
        let mut rng = crate::stress::Rng::new(0x2545_f491_4f6c_dd1d);
        let mut rnd = || rng.unit() as f32;
        let mut boxes = Vec::new();
        for _ in 0..400 {
            let c = Vec3A::new(rnd(), rnd(), rnd()) * 20.0 - 10.0;
            let h = Vec3A::new(rnd(), rnd(), rnd()) * 1.5 + 0.01;
            boxes.push(Aabb::new(c - h, c + h));
        }
        let bvh = obvhs::cwbvh::builder::build_cwbvh(
            &boxes,
            BvhBuildParams::medium_build(),
            &mut std::time::Duration::default(),
        );
        // A visit records the box and shrinks the extent to the box's entry distance when that
        // is nearer: the same rule for both walks, so their sequences can be compared.
        let entry = |o: Vec3A, d: Vec3A, b: &Aabb| {
            let inv = Vec3A::ONE / d;
            let (t0, t1) = ((b.min - o) * inv, (b.max - o) * inv);
            t0.min(t1).max_element()
        };
        let (mut packets, mut culled_walks, mut visits) = (0, 0, 0usize);
        for round in 0..3000 {
            let node = &bvh.nodes[(rnd() * bvh.nodes.len() as f32) as usize % bvh.nodes.len()];
            let present: Vec<usize> = (0..8).filter(|&c| !node.is_child_empty(c)).collect();
            let child = present[(rnd() * present.len() as f32) as usize % present.len()];
            let b = node.child_aabb(child);
            let e = node.compute_extent();
            let o = Vec3A::new(rnd(), rnd(), rnd()) * 60.0 - 30.0;
            // All lanes around one corner in most packets (the frustum culls a child only when
            // every lane misses it), around all eight in the others.
            let one = (rnd() * 8.0) as usize % 8;
            let rays: Vec<crate::RayInput> = (0..8)
                .map(|k| {
                    let c = if round % 4 == 0 { k } else { one };
                    // A corner, moved out by (about) the walk's slack, which widens the box by
                    // `GRID_SLACK + |local|·ORIGIN_SLACK` grid steps on every side (`local` the
                    // origin in the node's grid), and a few ulps either way.
                    let corner = Vec3A::select(
                        glam::BVec3A::new(c & 1 != 0, c & 2 != 0, c & 4 != 0),
                        b.max,
                        b.min,
                    );
                    let out = Vec3A::select(
                        glam::BVec3A::new(c & 1 != 0, c & 2 != 0, c & 4 != 0),
                        Vec3A::ONE,
                        -Vec3A::ONE,
                    );
                    let f = [0.0, 1.0, 1.0, 1.0, 0.999, 1.001][(rnd() * 6.0) as usize % 6];
                    let local = (o - Vec3A::from(node.p)) / e;
                    let slack = Vec3A::splat(GRID_SLACK) + local.abs() * ORIGIN_SLACK;
                    let mut t = corner + out * e * slack * f;
                    for a in 0..3 {
                        let nudge = (rnd() * 7.0) as i32 - 3;
                        t[a] = f32::from_bits((t[a].to_bits() as i32 + nudge) as u32);
                    }
                    let d = t - o;
                    crate::RayInput {
                        origin: o.to_array(),
                        direction: d.to_array(),
                        tmin: 0.0,
                        tmax: if (round + k) % 7 == 0 {
                            0.5 + rnd()
                        } else {
                            f32::INFINITY
                        },
                    }
                })
                .collect();
            // SAFETY: the CPU has AVX2.
            let Some(packet) = (unsafe { Packet8::from_rays(&rays) }) else {
                continue;
            };
            assert!(
                packet.frustum.is_some(),
                "one finite origin: the frustum is used"
            );
            packets += 1;
            let mut got: [Vec<u32>; 8] = Default::default();
            let mut tmax: [f32; 8] = std::array::from_fn(|k| rays[k].tmax);
            // SAFETY: as above.
            unsafe {
                traverse_packet8(
                    &bvh,
                    &packet,
                    &mut tmax,
                    |_| {},
                    |lanes, prim, tmax| {
                        for k in (0..8).filter(|k| lanes & (1 << k) != 0) {
                            got[k].push(prim);
                            let r = &rays[k];
                            let (o, d) = (Vec3A::from(r.origin), Vec3A::from(r.direction));
                            let t =
                                entry(o, d, &boxes[bvh.primitive_indices[prim as usize] as usize]);
                            if t > r.tmin && t < tmax[k] {
                                tmax[k] = t;
                            }
                        }
                        0
                    },
                )
            };
            for (k, r) in rays.iter().enumerate() {
                let (o, d) = (Vec3A::from(r.origin), Vec3A::from(r.direction));
                let mut want = Vec::new();
                traverse(
                    &bvh,
                    &BoxRay::new(o, d),
                    r.tmin,
                    r.tmax,
                    &(),
                    |prim, tmax| {
                        want.push(prim);
                        let t = entry(o, d, &boxes[bvh.primitive_indices[prim as usize] as usize]);
                        // `None` would end the walk.
                        Some(if t > r.tmin && t < tmax { t } else { tmax })
                    },
                );
                assert_eq!(got[k], want, "round {round}, lane {k}");
                visits += want.len();
            }
            culled_walks += got.iter().any(|g| !g.is_empty()) as usize;
        }
        assert!(packets > 1500, "{packets} packets shared an octant");
        assert!(
            visits > packets * 4,
            "{visits} visits: the rays reach the boxes"
        );
        assert!(
            culled_walks > packets / 2,
            "{culled_walks} packets visited a box"
        );
    }

    /// The SSE and scalar node tests (and the AVX2 one, where the CPU has it) agree child for
    /// child, on rays in every octant, axis-parallel rays included.
    #[test]
    fn sse_and_scalar_node_tests_agree() {
        let mut boxes = Vec::new();
        let mut s = 7u32;
        let mut rnd = || {
            s ^= s << 13;
            s ^= s >> 17;
            s ^= s << 5;
            (s as f32 / u32::MAX as f32) * 2.0 - 1.0
        };
        for _ in 0..300 {
            let c = Vec3A::new(rnd(), rnd(), rnd()) * 10.0;
            let h = Vec3A::new(rnd().abs(), rnd().abs(), rnd().abs());
            boxes.push(Aabb::new(c - h, c + h));
        }
        let bvh = obvhs::cwbvh::builder::build_cwbvh(
            &boxes,
            BvhBuildParams::medium_build(),
            &mut std::time::Duration::default(),
        );
        for k in 0..2000 {
            let o = Vec3A::new(rnd(), rnd(), rnd()) * 15.0;
            let mut d = Vec3A::new(rnd(), rnd(), rnd());
            if k % 3 == 0 {
                d[k % 5 % 3] = 0.0;
            }
            let ray = BoxRay::new(o, d);
            for node in &bvh.nodes {
                assert_eq!(
                    intersect_node_scalar(node, &ray, 0.0, f32::INFINITY),
                    intersect_node_sse(node, &ray, 0.0, f32::INFINITY)
                );
                if std::is_x86_feature_detected!("avx2") {
                    for (t0, t1) in [(0.0, f32::INFINITY), (0.5, 3.0), (2.0, 1.0)] {
                        // SAFETY: the CPU has AVX2.
                        let wide = unsafe { child_mask_avx2(node, &ray, t0, t1) };
                        assert_eq!(wide, child_mask_sse(node, &ray, t0, t1));
                    }
                }
            }
        }
    }
}
