//! The binary BVH → CWBVH conversion (Ylitie et al. 2017), on rayon.
//!
//! obvhs's `bvh2_to_cwbvh` (children ordered by octant, no exact node boxes) is the definition:
//! this produces its `CwBvh`, node for node and index for index (`tests/convert.rs` compares
//! the two), but it is serial, and it was 40% of a build after obvhs's own stages went
//! parallel. Here:
//! - the cost table is filled bottom-up with the two subtrees of each node near the root
//!   computed in parallel (each node writes only its own 7 decisions);
//! - the nodes are laid out depth first as obvhs lays them out, but each internal child of a
//!   node near the root is converted into buffers of its own, in parallel, which are then
//!   concatenated: a subtree's nodes and primitives are contiguous in the depth-first layout, so
//!   joining them only adds the subtree's start to its indices.

use crate::prefetch;
use glam::Vec3A;
use obvhs::bvh2::Bvh2;
use obvhs::cwbvh::node::CwBvhNode;
use obvhs::cwbvh::CwBvh;

/// obvhs's cost of a primitive relative to a node.
const PRIM_COST: f32 = 0.3;
/// `1 / 255`: child planes are quantized to bytes.
const DENOM: f32 = 1.0 / 255.0;
const INVALID32: u32 = u32::MAX;
/// Levels of the binary tree (cost table) and of the wide tree (layout) whose subtrees are
/// handed to rayon: enough tasks to balance two to eight threads, few enough that the copies
/// of concatenation stay small.
const PARALLEL_BVH2_LEVELS: u32 = 8;
const PARALLEL_CW_LEVELS: u32 = 2;

/// What the cost pass decides for a node given `i` (0 to 6) more children to distribute
/// (obvhs's `Decision` without its cost, which only the parent's decision reads: the costs are
/// returned up the recursion), in one byte: the kind in bits 0–1, the counts given to the left
/// and right child in bits 2–4 and 5–7 ([`NO_SPLIT`] when there is none). A node's seven are
/// one `u64`, which never straddles a cache line: the table is 8 bytes a node, where obvhs's
/// decisions are 56 (and the 21-byte entries before straddled a line one time in three).
#[derive(Clone, Copy)]
struct Choice(u8);

/// The count of a choice without a split (costs that overflowed to infinity leave it unset).
const NO_SPLIT: u8 = 7;

/// A node's seven choices, choice `i` in byte `i`; zero is seven `Leaf` choices (the entry of
/// every PLOC leaf).
type Entry = u64;

impl Choice {
    /// `left` and `right` are at most 6, or [`NO_SPLIT`].
    fn new(kind: Kind, left: u8, right: u8) -> Choice {
        Choice(kind as u8 | (left << 2) | (right << 5))
    }

    /// Choice `i` (0 to 6) of `entry`.
    fn of(entry: Entry, i: usize) -> Choice {
        Choice((entry >> (8 * i)) as u8)
    }

    fn kind(self) -> Kind {
        match self.0 & 3 {
            0 => Kind::Leaf,
            1 => Kind::Internal,
            _ => Kind::Distribute,
        }
    }

    fn left(self) -> u8 {
        (self.0 >> 2) & 7
    }

    fn right(self) -> u8 {
        self.0 >> 5
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
enum Kind {
    Leaf = 0,
    Internal = 1,
    Distribute = 2,
}

/// The choice table, written by tasks at disjoint nodes.
#[derive(Clone, Copy)]
struct Table(*mut Entry);
// SAFETY: each task writes only the entries of the nodes of its own subtree.
unsafe impl Send for Table {}
unsafe impl Sync for Table {}

/// obvhs's `build_cwbvh` (no spatial splits) with this conversion: PLOC, reinsertion, then
/// the wide tree; sets the three stages' times in `phases`.
pub(crate) fn build<T: obvhs::Boundable>(
    prims: &[T],
    config: obvhs::BvhBuildParams,
    phases: &mut crate::BuildPhases,
) -> CwBvh {
    let bvh2 = binary(prims, &config, phases);
    let start = std::time::Instant::now();
    let wide = bvh2_to_cwbvh(&bvh2, config.max_prims_per_leaf);
    phases.wide = start.elapsed();
    wide
}

/// obvhs's binary tree: PLOC, then reinsertion.
fn binary<T: obvhs::Boundable>(
    prims: &[T],
    config: &obvhs::BvhBuildParams,
    phases: &mut crate::BuildPhases,
) -> Bvh2 {
    let start = std::time::Instant::now();
    let mut bvh2 = obvhs::ploc::PlocBuilder::with_capacity(prims.len()).build(
        config.ploc_search_distance,
        prims,
        (0..prims.len() as u32).collect(),
        config.sort_precision,
        config.search_depth_threshold,
    );
    phases.ploc = start.elapsed();
    let start = std::time::Instant::now();
    obvhs::bvh2::reinsertion::ReinsertionOptimizer::default().run(
        &mut bvh2,
        config.reinsertion_batch_ratio,
        None,
    );
    phases.reinsertion = start.elapsed();
    bvh2
}

/// Converts `bvh2` (one primitive per leaf, as PLOC builds it) with at most
/// `max_prims_per_leaf` (1 to 3) primitives per wide leaf, on the current rayon pool.
pub(crate) fn bvh2_to_cwbvh(bvh2: &Bvh2, max_prims_per_leaf: u32) -> CwBvh {
    if bvh2.nodes.is_empty() {
        return CwBvh::default();
    }
    let mut choices: Vec<Entry> = vec![0; bvh2.nodes.len()];
    let table = Table(choices.as_mut_ptr());
    cost(bvh2, table, 0, max_prims_per_leaf.clamp(1, 3), 0);
    let conv = Converter {
        bvh2,
        choices: &choices,
    };
    let mut sub = Subtree {
        nodes: Vec::with_capacity(bvh2.primitive_indices.len() / 2),
        prims: Vec::with_capacity(bvh2.primitive_indices.len()),
    };
    conv.convert(0, &mut sub, 0);
    CwBvh {
        nodes: sub.nodes,
        primitive_indices: sub.prims,
        total_aabb: *bvh2.nodes[0].aabb(),
        exact_node_aabbs: None,
        uses_spatial_splits: bvh2.uses_spatial_splits,
    }
}

/// Fills the choices of `node`'s subtree; returns its costs and primitive count (obvhs's
/// `calculate_cost_impl`, the same sums and comparisons).
fn cost(
    bvh2: &Bvh2,
    table: Table,
    node_index: usize,
    max_prims: u32,
    level: u32,
) -> ([f32; 7], u32) {
    let node = &bvh2.nodes[node_index];
    let half_area = node.aabb().half_area();
    let first = node.first_index as usize;
    // SAFETY: the index is within the table (one entry per node), and no other task writes it.
    let set = |d: [u8; 8]| unsafe { *table.0.add(node_index) = Entry::from_le_bytes(d) };
    if node.prim_count != 0 {
        // A leaf of PLOC's tree holds one primitive. Its entry is left as the table was made
        // (every choice `Leaf`, which is what the conversion reads for it): half the nodes
        // are leaves, and each store went to a line not otherwise touched.
        return (
            [half_area * node.prim_count as f32 * PRIM_COST; 7],
            node.prim_count,
        );
    }
    // The walk's loads form one dependent chain down the tree, each a likely cache miss on
    // big trees: ask for the grandchildren now, so their lines arrive while the children's
    // subtrees are walked.
    for child in &bvh2.nodes[first..first + 2] {
        if child.prim_count == 0 {
            prefetch_pair(bvh2, child.first_index as usize);
        }
    }
    let ((l, a), (r, b)) = if level < PARALLEL_BVH2_LEVELS {
        rayon::join(
            || cost(bvh2, table, first, max_prims, level + 1),
            || cost(bvh2, table, first + 1, max_prims, level + 1),
        )
    } else {
        (
            cost(bvh2, table, first, max_prims, level + 1),
            cost(bvh2, table, first + 1, max_prims, level + 1),
        )
    };
    let num_primitives = a + b;
    let mut c = [0.0f32; 7];
    let mut d = [0u8; 8];
    {
        let cost_leaf = if num_primitives <= max_prims {
            num_primitives as f32 * half_area * PRIM_COST
        } else {
            f32::INFINITY
        };
        let (cost_distribute, k) =
            first_min(f32::INFINITY, (0..7).map(|k| (l[k] + r[6 - k], true)));
        let (left, right) = match k {
            usize::MAX => (NO_SPLIT, NO_SPLIT),
            k => (k as u8, 6 - k as u8),
        };
        let cost_internal = cost_distribute + half_area;
        let leaf = cost_leaf < cost_internal;
        c[0] = if leaf { cost_leaf } else { cost_internal };
        let kind = if leaf { Kind::Leaf } else { Kind::Internal };
        d[0] = Choice::new(kind, left, right).0;
    }
    for i in 1..7 {
        let (cost_distribute, k) = first_min(c[i - 1], (0..i).map(|k| (l[k] + r[i - k - 1], true)));
        c[i] = cost_distribute;
        d[i] = match k {
            usize::MAX => d[i - 1],
            k => Choice::new(Kind::Distribute, k as u8, (i - k - 1) as u8).0,
        };
    }
    set(d);
    (c, num_primitives)
}

/// Starts loading the sibling pair of binary nodes at `first` (96 bytes, up to three lines).
#[inline(always)]
fn prefetch_pair(bvh2: &Bvh2, first: usize) {
    if let Some(pair) = bvh2.nodes.get(first..first + 2) {
        prefetch::lines(pair);
    }
}

/// The value and index of the first eligible value below `start` and below every eligible
/// value before it (obvhs's `if ok && x < best { best = x }` scans), picked without branches,
/// which mispredicted on most nodes; the index is `usize::MAX` when none is below `start`.
#[inline(always)]
fn first_min(start: f32, values: impl Iterator<Item = (f32, bool)>) -> (f32, usize) {
    let (mut m, mut at) = (start, usize::MAX);
    for (i, (x, ok)) in values.enumerate() {
        let take = ok & (x < m);
        m = if take { x } else { m };
        at = if take { i } else { at };
    }
    (m, at)
}

/// Wide nodes and primitive indices of one subtree, its root first; indices local to it.
struct Subtree {
    nodes: Vec<CwBvhNode>,
    prims: Vec<u32>,
}

struct Converter<'a> {
    bvh2: &'a Bvh2,
    choices: &'a [Entry],
}

impl Converter<'_> {
    /// Appends the wide node of `bvh2` node `node_index2` to `out` (its descendants after it,
    /// depth first, as obvhs's `convert_to_cwbvh_impl`).
    fn convert(&self, node_index2: usize, out: &mut Subtree, level: u32) {
        let at = out.nodes.len();
        out.nodes.push(CwBvhNode::default());
        let (mut node, children, internal) = self.encode(node_index2, out);
        node.child_base_idx = out.nodes.len() as u32;
        out.nodes
            .resize(out.nodes.len() + internal.len(), CwBvhNode::default());
        let base = node.child_base_idx as usize;
        // On one thread the subtrees would only be converted apart and copied together.
        if level < PARALLEL_CW_LEVELS && internal.len() > 1 && rayon::current_num_threads() > 1 {
            use rayon::prelude::*;
            let subs: Vec<Subtree> = internal
                .as_slice()
                .par_iter()
                .map(|&c| {
                    let mut s = Subtree {
                        nodes: Vec::new(),
                        prims: Vec::new(),
                    };
                    self.convert(children[c as usize] as usize, &mut s, level + 1);
                    s
                })
                .collect();
            for (j, s) in subs.into_iter().enumerate() {
                // The subtree's root goes to its slot among the children; its descendants
                // follow everything before them.
                let desc = out.nodes.len() as u32;
                let prim = out.prims.len() as u32;
                let fix = |mut n: CwBvhNode| {
                    n.child_base_idx = desc + n.child_base_idx - 1;
                    n.primitive_base_idx += prim;
                    n
                };
                out.nodes[base + j] = fix(s.nodes[0]);
                out.nodes.extend(s.nodes[1..].iter().map(|&n| fix(n)));
                out.prims.extend_from_slice(&s.prims);
            }
        } else {
            for (j, &c) in internal.as_slice().iter().enumerate() {
                self.convert_at(base + j, children[c as usize] as usize, out);
            }
        }
        out.nodes[at] = node;
    }

    /// [`Converter::convert`] for a node whose slot is already allocated at `slot`.
    fn convert_at(&self, slot: usize, node_index2: usize, out: &mut Subtree) {
        let (mut node, children, internal) = self.encode(node_index2, out);
        node.child_base_idx = out.nodes.len() as u32;
        out.nodes
            .resize(out.nodes.len() + internal.len(), CwBvhNode::default());
        out.nodes[slot] = node;
        for (j, &c) in internal.as_slice().iter().enumerate() {
            self.convert_at(
                node.child_base_idx as usize + j,
                children[c as usize] as usize,
                out,
            );
        }
    }

    /// The wide node of `node_index2` without its child base; appends its leaf children's
    /// primitives to `out.prims`. Returns the node, its children by slot and the slots of its
    /// internal children.
    fn encode(&self, node_index2: usize, out: &mut Subtree) -> (CwBvhNode, [u32; 8], Slots) {
        let bvh2 = self.bvh2;
        let mut node = CwBvhNode::default();
        let aabb = bvh2.nodes[node_index2].aabb();
        let p = aabb.min;
        node.p = p.into();
        let e = ((aabb.max - aabb.min).max(Vec3A::splat(1e-20)) * DENOM)
            .log2()
            .ceil()
            .exp2();
        let rcp_e = 1.0 / e;
        node.e = [
            (e.x.to_bits() >> 23) as u8,
            (e.y.to_bits() >> 23) as u8,
            (e.z.to_bits() >> 23) as u8,
        ];
        let mut children = [INVALID32; 8];
        let mut count = 0u32;
        self.children(node_index2, &mut children, &mut count, 0);
        self.order_children(node_index2, &mut children, count as usize);
        node.imask = 0;
        node.primitive_base_idx = out.prims.len() as u32;
        let mut internal = Slots::default();
        let mut num_primitives = 0u32;
        // Which children are wide leaves. Their primitives are gathered below one after
        // another, each a short walk of its own: start every first step now.
        let mut leaves = [false; 8];
        for (leaf, &child) in leaves.iter_mut().zip(&children) {
            *leaf = child != INVALID32
                && Choice::of(self.choices[child as usize], 0).kind() == Kind::Leaf;
            if *leaf {
                let n = &bvh2.nodes[child as usize];
                if n.is_leaf() {
                    prefetch::item(&bvh2.primitive_indices, n.first_index as usize);
                } else {
                    prefetch_pair(bvh2, n.first_index as usize);
                }
            }
        }
        for (i, &child) in children.iter().enumerate() {
            if child == INVALID32 {
                continue;
            }
            let child_aabb = bvh2.nodes[child as usize].aabb();
            let lo = ((child_aabb.min - p) * rcp_e)
                .floor()
                .clamp(Vec3A::ZERO, Vec3A::splat(255.0));
            let hi = ((child_aabb.max - p) * rcp_e)
                .ceil()
                .clamp(Vec3A::ZERO, Vec3A::splat(255.0));
            node.child_min_x[i] = lo.x as u8;
            node.child_min_y[i] = lo.y as u8;
            node.child_min_z[i] = lo.z as u8;
            node.child_max_x[i] = hi.x as u8;
            node.child_max_y[i] = hi.y as u8;
            node.child_max_z[i] = hi.z as u8;
            if leaves[i] {
                let n = self.leaf_primitives(child as usize, &mut out.prims);
                // The three high bits count the leaf's primitives in unary.
                node.child_meta[i] = num_primitives as u8
                    | match n {
                        1 => 0b0010_0000,
                        2 => 0b0110_0000,
                        _ => 0b1110_0000,
                    };
                num_primitives += n;
            } else {
                node.imask |= 1 << i;
                node.child_meta[i] = (24 + i as u8) | 0b0010_0000;
                internal.push(i);
                // What encoding this child will read first: its choices, its two children
                // and theirs (as in the cost pass, the lines arrive while its elder siblings'
                // subtrees are converted).
                let first = bvh2.nodes[child as usize].first_index as usize;
                prefetch::item(self.choices, child as usize);
                prefetch::item(self.choices, first);
                prefetch_pair(bvh2, first);
            }
        }
        (node, children, internal)
    }

    /// Appends the primitives under `node_index2` (left first); returns how many.
    fn leaf_primitives(&self, node_index2: usize, prims: &mut Vec<u32>) -> u32 {
        let node = &self.bvh2.nodes[node_index2];
        if node.is_leaf() {
            prims.push(self.bvh2.primitive_indices[node.first_index as usize]);
            return node.prim_count;
        }
        self.leaf_primitives(node.first_index as usize, prims)
            + self.leaf_primitives(node.first_index as usize + 1, prims)
    }

    /// The wide node's children: obvhs's `get_children`.
    fn children(&self, node_index2: usize, children: &mut [u32; 8], count: &mut u32, i: usize) {
        let node = &self.bvh2.nodes[node_index2];
        if node.is_leaf() {
            children[*count as usize] = node_index2 as u32;
            *count += 1;
            return;
        }
        let d = Choice::of(self.choices[node_index2], i);
        let first = node.first_index as usize;
        for (child, k) in [(first, d.left()), (first + 1, d.right())] {
            // A choice without a split takes the child whole.
            if k != NO_SPLIT
                && Choice::of(self.choices[child], k as usize).kind() == Kind::Distribute
            {
                self.children(child, children, count, k as usize);
            } else {
                children[*count as usize] = child as u32;
                *count += 1;
            }
        }
    }

    /// Slots by octant, greedily (obvhs's `order_children`): over the unplaced children and
    /// free slots, the smallest `diagonal(slot) · (child centre − node centre)` is placed
    /// first, so a ray's octant gives a near-to-far order.
    fn order_children(&self, node_index2: usize, children: &mut [u32; 8], count: usize) {
        let nodes = &self.bvh2.nodes;
        let p = nodes[node_index2].aabb().center();
        let mut cost = [[f32::MAX; 8]; 8];
        for (row, &child) in cost.iter_mut().zip(&children[..count]) {
            let v = nodes[child as usize].aabb().center() - p;
            for (s, c) in row.iter_mut().enumerate() {
                let d = Vec3A::new(
                    if s & 0b100 != 0 { -1.0 } else { 1.0 },
                    if s & 0b010 != 0 { -1.0 } else { 1.0 },
                    if s & 0b001 != 0 { -1.0 } else { 1.0 },
                );
                *c = d.dot(v);
            }
        }
        // Each round places the first (child, slot) pair in row order with the least cost, as
        // obvhs's scan of every pair does; here each unplaced child keeps the least cost over
        // the free slots and its first slot, and only the children whose slot was just taken
        // look again (about a third of the comparisons, and fewer mispredicted branches).
        let mut filled = [false; 8];
        let best = |row: &[f32; 8], filled: &[bool; 8]| {
            first_min(f32::MAX, (0..8).map(|s| (row[s], !filled[s])))
        };
        let mut least = [(f32::MAX, usize::MAX); 8];
        for c in 0..count {
            least[c] = best(&cost[c], &filled);
        }
        let mut assignment = [usize::MAX; 8];
        for _ in 0..count {
            let unplaced = |c: usize| (least[c].0, assignment[c] == usize::MAX);
            let (_, child) = first_min(f32::MAX, (0..count).map(unplaced));
            if child == usize::MAX {
                break;
            }
            let slot = least[child].1;
            filled[slot] = true;
            assignment[child] = slot;
            for c in 0..count {
                if assignment[c] == usize::MAX && least[c].1 == slot {
                    least[c] = best(&cost[c], &filled);
                }
            }
        }
        let original = std::mem::replace(children, [INVALID32; 8]);
        for c in 0..count {
            children[assignment[c]] = original[c];
        }
    }
}

/// The slots of a node's internal children, in slot order (at most 8).
#[derive(Default)]
struct Slots {
    slots: [u8; 8],
    len: usize,
}

impl Slots {
    fn push(&mut self, slot: usize) {
        self.slots[self.len] = slot as u8;
        self.len += 1;
    }

    fn len(&self) -> usize {
        self.len
    }

    fn as_slice(&self) -> &[u8] {
        &self.slots[..self.len]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stress;

    fn ploc<T: obvhs::Boundable>(prims: &[T]) -> Bvh2 {
        binary(
            prims,
            &obvhs::BvhBuildParams::medium_build(),
            &mut crate::BuildPhases::default(),
        )
    }

    fn triangles(mesh: &crate::TriangleMesh) -> Vec<obvhs::triangle::Triangle> {
        mesh.indices
            .iter()
            .map(|t| {
                let v = |i: u32| Vec3A::from_array(mesh.positions[i as usize]);
                obvhs::triangle::Triangle {
                    v0: v(t[0]),
                    v1: v(t[1]),
                    v2: v(t[2]),
                }
            })
            .collect()
    }

    /// obvhs's conversion and ours give the same tree, node for node, for every leaf size
    /// and on 1 and 2 threads; on meshes with shared edges, a flat grid (equal costs and
    /// centres everywhere), tiny and single-primitive trees, and procedural boxes.
    #[test]
    fn the_conversion_is_obvhs_node_for_node() {
        let meshes = [
            stress::icosphere(5, 1.0, [0.0; 3]),
            stress::torus(1.2, 0.4, 120, 40, [0.3, 0.0, -0.2]),
            stress::cube_grid(12, 1.0, [0.0; 3]),
            stress::icosphere(0, 1.0, [0.0; 3]),
        ];
        let mut trees: Vec<Bvh2> = meshes.iter().map(|m| ploc(&triangles(m))).collect();
        let one = triangles(&meshes[3])[..1].to_vec();
        trees.push(ploc(&one));
        let boxes: Vec<obvhs::aabb::Aabb> = (0..3000)
            .map(|i| {
                let f = i as f32;
                let lo = Vec3A::new((f * 0.37).sin(), (f * 0.11).cos(), (f * 0.05).sin()) * 4.0;
                obvhs::aabb::Aabb::new(lo, lo + Vec3A::splat(0.1 + (i % 7) as f32 * 0.05))
            })
            .collect();
        trees.push(ploc(&boxes));
        for (n, bvh2) in trees.iter().enumerate() {
            for max_prims in 1..=3 {
                let want = obvhs::cwbvh::bvh2_to_cwbvh::bvh2_to_cwbvh(bvh2, max_prims, true, false);
                for threads in [1, 2] {
                    let got = rayon::ThreadPoolBuilder::new()
                        .num_threads(threads)
                        .build()
                        .unwrap()
                        .install(|| bvh2_to_cwbvh(bvh2, max_prims));
                    assert_eq!(got.nodes.len(), want.nodes.len(), "tree {n}");
                    for (i, (a, b)) in got.nodes.iter().zip(&want.nodes).enumerate() {
                        assert!(a == b, "tree {n}, {max_prims} per leaf, {threads} threads: node {i} differs:\n{a:?}\n{b:?}");
                    }
                    assert_eq!(
                        got, want,
                        "tree {n}, {max_prims} per leaf, {threads} threads"
                    );
                }
            }
        }
    }
}
