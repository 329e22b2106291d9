//! `DispatchRays` and compute dispatches: tiles and thread groups over rayon, per-thread
//! state, and the report of a dispatch (statistics, print log, the first error).

use crate::group::{run_lanes, GroupLink, LaneThread};
use crate::host::{Inv, HOST};
use crate::{Bindings, Pipeline, RuntimeError, SourceOffset};
use dxr_abi::{ComputeIds, InvocationCtx, ResourceDesc, Stage};
use rayon::prelude::*;
use std::cell::RefCell;
use std::ffi::c_void;
use std::time::{Duration, Instant};

/// How to run a dispatch.
#[derive(Clone, Debug)]
pub struct DispatchOptions {
    /// Worker threads (`None`: one per core). The output does not depend on it.
    pub threads: Option<usize>,
    /// Tile edge in threads; tiles are the unit of parallel work.
    pub tile: u32,
    /// Counts finished tiles, for progress displays.
    pub progress: Option<std::sync::Arc<Progress>>,
    /// How many `printf` lines the dispatch keeps: those of the lowest thread indices (in each
    /// thread, its first ones), so the log does not depend on scheduling.
    pub print_limit: usize,
    /// Keep only the `printf` lines of the thread at this dispatch index (`DispatchRaysIndex`,
    /// or `SV_DispatchThreadID`).
    pub print_filter: Option<[u32; 3]>,
    /// Loop iterations one function call may run before its thread is stopped as an endless
    /// loop; the dispatch then skips the threads not yet started.
    pub loop_limit: u64,
    /// Log what the pipeline does for the thread at this dispatch index (each TraceRay, every
    /// candidate and what decided it, ReportHit, the shader that ran, the payload after it,
    /// CallShader) as `trace` lines of the print log, between its `printf` lines.
    pub trace: Option<[u32; 3]>,
    /// A testing aid: this host function panics whenever it is called, to check that a panic
    /// in the runtime stops the dispatch with an error instead of aborting the process.
    #[doc(hidden)]
    pub panic_in: Option<dxr_abi::HostFn>,
    /// Lanes per wave (`WaveGetLaneCount()`): a power of two from 4 to 128. Waves are
    /// consecutive threads of a tile (ray generation, row by row) or of a thread group
    /// (compute, in `SV_GroupIndex` order); a compute entry's `[WaveSize]` takes precedence.
    pub wave_size: u32,
    /// Every TraceRay takes the general candidate visitor, also where the opaque-triangle path
    /// applies (`spec/pipeline.md`, "Traversal paths"): the same results, slower; for comparing
    /// the two.
    pub visitor_traversal: bool,
    /// Count, per thread, what its rays did ([`Heat`], in [`DispatchStats::heat`]): for
    /// heatmaps. Off, the walks count nothing and cost nothing more.
    pub heatmap: bool,
    /// `Some((i, n))`: run only the tiles (for a compute launch, the thread groups) whose index
    /// in launch order (row by row) is `i` modulo `n`, for a render split over `n` processes.
    /// The threads that run compute what they would in the whole dispatch.
    pub shard: Option<(u32, u32)>,
    /// `dx::MaybeReorderThread` sorts the ray-generation threads of each tile (of each wave,
    /// when the entry uses wave intrinsics) that reach it (`spec/pipeline.md`, "Shader
    /// execution reordering"); off, it does nothing and threads run one after another. The
    /// results are the same either way.
    pub reorder: bool,
    /// Ray-generation threads run in blocks of 4 × 2 pixels that trace their rays together:
    /// the rays of a block that need only the nearest (or first) opaque triangle are walked as
    /// one 8-ray packet (`spec/pipeline.md`, "Packets"). The results are the same either way;
    /// off, threads run one after another. Used where the CPU has AVX2, the launch entry
    /// traces rays itself, every bound structure is a single instance, and neither waves,
    /// reordering nor heatmaps apply; rounds of rays that are not walked together go back to
    /// one at a time.
    pub packets: bool,
}

/// One TraceRay of the thread of [`DispatchOptions::trace`], for drawing its ray tree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RaySegment {
    /// Its recursion level (1: traced by the launch shader).
    pub depth: u32,
    /// World-space origin and direction.
    pub origin: [f32; 3],
    /// World-space direction.
    pub direction: [f32; 3],
    /// Where the segment starts (`TMin`).
    pub tmin: f32,
    /// Where it ends: the committed hit's `t`, or `TMax` for a miss.
    pub tend: f32,
    /// Whether a hit was committed.
    pub hit: bool,
    /// The ray flags it was traced with.
    pub flags: u32,
}

/// What one thread's rays and shaders did, for heatmaps ([`DispatchOptions::heatmap`]):
/// summed over every TraceRay and RayQuery of the thread, nested ones included.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Heat {
    /// BVH nodes of bottom-level structures whose children were tested.
    pub nodes: u64,
    /// Ray-triangle tests.
    pub triangles: u64,
    /// Ray-box tests of procedural primitives.
    pub boxes: u64,
    /// Any-hit shader invocations.
    pub any_hit: u64,
    /// The deepest TraceRay recursion level reached (0: no TraceRay).
    pub depth: u32,
    /// Wall time of the thread's launch shader, everything it called included.
    pub time: Duration,
}

impl Heat {
    /// Adds what a walk counted.
    pub(crate) fn add_walk(&mut self, c: &dxr_scene::WalkCounter) {
        self.nodes += c.nodes();
        self.triangles += c.triangles();
        self.boxes += c.boxes();
    }
}

/// The wave sizes D3D allows.
pub const WAVE_SIZES: std::ops::RangeInclusive<u32> = 4..=128;

/// One `printf` of a shader invocation.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PrintLine {
    /// The dispatch index of the thread (`DispatchRaysIndex` or `SV_DispatchThreadID`).
    pub index: [u32; 3],
    /// The entry point that printed it.
    pub shader: String,
    /// What it printed.
    pub text: String,
}

/// The `printf` log of a dispatch, ordered by thread index and then by print order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PrintLog {
    /// The lines kept.
    pub lines: Vec<PrintLine>,
    /// Lines past [`DispatchOptions::print_limit`], counted but not kept.
    pub dropped: u64,
}

/// Progress of a running dispatch, readable from another thread.
#[derive(Debug, Default)]
pub struct Progress {
    /// Tiles finished.
    pub done: std::sync::atomic::AtomicU64,
    /// Tiles in all (set when the dispatch starts).
    pub total: std::sync::atomic::AtomicU64,
}

impl Default for DispatchOptions {
    fn default() -> Self {
        DispatchOptions {
            threads: None,
            tile: 16,
            progress: None,
            print_limit: 1000,
            print_filter: None,
            trace: None,
            loop_limit: 1 << 30,
            panic_in: None,
            wave_size: 32,
            visitor_traversal: false,
            heatmap: false,
            shard: None,
            reorder: true,
            packets: true,
        }
    }
}

/// What a dispatch did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DispatchStats {
    /// `TraceRay` calls.
    pub rays: u64,
    /// Rays with NaN components or an invalid extent, treated as misses ([policy], fact sheet §6).
    pub invalid_rays: u64,
    /// `TraceRay` calls with an invalid flag combination (applied as given).
    pub invalid_flag_rays: u64,
    /// `TraceRay` calls that could meet only opaque triangles without culling, traced without a
    /// candidate visitor (the same result, less work per candidate).
    pub opaque_rays: u64,
    /// `dx::MaybeReorderThread` calls that sorted their thread among others
    /// ([`DispatchOptions::reorder`]).
    pub reorders: u64,
    /// Rays walked in 8-ray packets ([`DispatchOptions::packets`]).
    pub packet_rays: u64,
    /// Triangle candidates whose opacity micromap state was known (transparent or opaque),
    /// so that no any-hit shader had to decide them.
    pub omm_resolved: u64,
    /// Of those, the ones that would have run an any-hit shader without the micromap.
    pub any_hit_saved: u64,
    /// Wall time of the dispatch.
    pub time: Duration,
    /// What the shaders printed.
    pub prints: PrintLog,
    /// Worker threads used.
    pub threads: usize,
    /// With [`DispatchOptions::heatmap`], each thread's [`Heat`], by linear index (x fastest,
    /// then y, then z, over the dispatch's threads); else empty.
    pub heat: Vec<Heat>,
    /// With [`DispatchOptions::trace`], that thread's TraceRays in the order they were traced
    /// (a parent before the rays its shaders trace).
    pub ray_tree: Vec<RaySegment>,
}

/// Worker stacks are big enough for 31 nested TraceRay levels with large payloads.
pub(crate) const WORKER_STACK: usize = 64 << 20;

/// The largest grid DXR allows (width × height × depth).
/// The most worker threads a dispatch starts.
pub const MAX_WORKERS: usize = 1024;
pub(crate) const MAX_GRID: u64 = 1 << 30;

/// D3D12_CS_DISPATCH_MAX_THREAD_GROUPS_PER_DIMENSION.
pub(crate) const MAX_GROUPS_PER_DIMENSION: u32 = 65535;

pub(crate) struct Shared<'a> {
    pub(crate) pipeline: &'a Pipeline,
    pub(crate) bindings: &'a Bindings,
    pub(crate) descs: *const ResourceDesc,
    /// Per hit group, miss and callable record with local root arguments: the descriptors its
    /// shaders see.
    pub(crate) record_descs: &'a [Option<Vec<ResourceDesc>>],
    pub(crate) miss_descs: &'a [Option<Vec<ResourceDesc>>],
    pub(crate) callable_descs: &'a [Option<Vec<ResourceDesc>>],
    pub(crate) dims: [u32; 3],
    pub(crate) print_limit: usize,
    pub(crate) print_filter: Option<[u32; 3]>,
    pub(crate) trace: Option<[u32; 3]>,
    pub(crate) loop_limit: u64,
    /// See [`DispatchOptions::panic_in`].
    pub(crate) panic_in: Option<dxr_abi::HostFn>,
    /// The launch's wave size (after `[WaveSize]`).
    pub(crate) wave_size: u32,
    /// See [`DispatchOptions::visitor_traversal`].
    pub(crate) visitor_traversal: bool,
    /// See [`DispatchOptions::heatmap`].
    pub(crate) heatmap: bool,
    /// [`DispatchOptions::reorder`], for an entry that reorders.
    pub(crate) reorder: bool,
    /// [`DispatchOptions::packets`], where it applies.
    pub(crate) packets: bool,
    /// Set when a thread ran out of loop budget: threads not yet started are skipped.
    pub(crate) stop: std::sync::atomic::AtomicBool,
    /// The structured buffers' hidden counters, by slot (copied back into the bindings).
    pub(crate) counters: Vec<std::sync::atomic::AtomicU32>,
}

// SAFETY: `descs` points at a descriptor array that outlives the dispatch and is only read.
unsafe impl Sync for Shared<'_> {}

/// The figures threads count, summed over a dispatch into [`DispatchStats`].
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Counts {
    pub(crate) rays: u64,
    pub(crate) invalid_rays: u64,
    pub(crate) invalid_flags: u64,
    pub(crate) opaque_rays: u64,
    pub(crate) reorders: u64,
    pub(crate) omm_resolved: u64,
    pub(crate) any_hit_saved: u64,
}

impl Counts {
    #[inline]
    pub(crate) fn add(&mut self, o: &Counts) {
        // Every field named, so that a new one cannot be forgotten here.
        let Counts {
            rays,
            invalid_rays,
            invalid_flags,
            opaque_rays,
            reorders,
            omm_resolved,
            any_hit_saved,
        } = o;
        self.rays += rays;
        self.invalid_rays += invalid_rays;
        self.invalid_flags += invalid_flags;
        self.opaque_rays += opaque_rays;
        self.reorders += reorders;
        self.omm_resolved += omm_resolved;
        self.any_hit_saved += any_hit_saved;
    }
}

/// Per ray-generation thread: the first error and counters.
#[derive(Default)]
pub(crate) struct ThreadState {
    pub(crate) error: Option<String>,
    /// Where in the source the error happened, when the runtime knows.
    pub(crate) error_at: Option<SourceOffset>,
    /// What the thread counted; only ever summed over the dispatch, so a packet lane keeps
    /// adding to its own for the threads it runs and hands the sum over once per tile.
    pub(crate) counts: Counts,
    /// Inline ray queries, indexed by handle.
    pub(crate) queries: Vec<crate::ray_query::Query>,
    /// `printf` output: (shader, text), at most the dispatch's limit.
    pub(crate) prints: Vec<(String, String)>,
    /// Prints past the limit.
    pub(crate) dropped_prints: u64,
    /// Only with [`DispatchOptions::heatmap`] (boxed: the state of every thread is moved
    /// around, and without heatmaps this stays one word).
    pub(crate) heat: Option<Box<Heat>>,
    /// The TraceRays of the thread of [`DispatchOptions::trace`].
    pub(crate) ray_tree: Vec<RaySegment>,
    /// The last TraceRay's (accel slot, walk flags, hit-group arguments' low bits) and what
    /// they decide ([`crate::trace::TraceMemo`]); fixed for a dispatch, so kept from thread to
    /// thread.
    pub(crate) trace_memo: Option<([u32; 3], crate::trace::TraceMemo)>,
}

impl ThreadState {
    /// A thread's state at its start.
    #[inline(always)]
    pub(crate) fn new(shared: &Shared) -> ThreadState {
        ThreadState {
            heat: shared.heatmap.then(Box::default),
            ..ThreadState::default()
        }
    }

    /// The state for the next thread run on a packet lane, after
    /// [`TileResult::thread_keeping_counts`] took what it keeps: as [`ThreadState::new`] but
    /// for the counts and the opaque-path answer, which carry over, field by field (building a
    /// new state and dropping the old one was 3% of a Lambert frame). Always inlined: as a
    /// call, its frame was a fifth of its cost, once per thread.
    #[inline(always)]
    pub(crate) fn reset(&mut self, shared: &Shared) {
        // Every field named, so that a new one cannot be forgotten here.
        let ThreadState {
            error,
            error_at,
            // Kept: the lane's sum, taken at the end of the tile.
            counts: _,
            queries,
            prints,
            dropped_prints,
            heat,
            ray_tree,
            // Kept: the answer does not depend on the thread.
            trace_memo: _,
        } = self;
        *error = None;
        *error_at = None;
        *dropped_prints = 0;
        queries.clear();
        prints.clear();
        if shared.heatmap {
            *heat = Some(Box::default());
        }
        ray_tree.clear();
    }

    /// A `trace` line of the thread's log (see [`DispatchOptions::trace`]).
    pub(crate) fn trace(&mut self, limit: usize, depth: u32, text: String) {
        if self.prints.len() >= limit {
            self.dropped_prints += 1;
            return;
        }
        self.prints.push((
            "trace".into(),
            format!("{}{text}", "  ".repeat(depth as usize)),
        ));
    }
}

#[derive(Default)]
pub(crate) struct TileResult {
    pub(crate) counts: Counts,
    pub(crate) packet_rays: u64,
    pub(crate) failed: u64,
    pub(crate) first_error: Option<(u64, [u32; 3], String, Option<SourceOffset>)>,
    /// (thread linear index, print order, line); trimmed to the limit on merge.
    pub(crate) prints: Vec<(u64, u32, PrintLine)>,
    pub(crate) dropped_prints: u64,
    pub(crate) print_limit: usize,
    /// Each finished thread's heat, with [`DispatchOptions::heatmap`].
    pub(crate) heat: Vec<(u64, Heat)>,
    pub(crate) ray_tree: Vec<RaySegment>,
}

impl TileResult {
    /// Adds one finished thread; `linear` orders threads for picking the error to report.
    pub(crate) fn thread(&mut self, linear: u64, index: [u32; 3], status: u32, mut t: ThreadState) {
        self.thread_ref(linear, index, status, &mut t)
    }

    /// [`TileResult::thread`] taking what it keeps out of `t`, which is left to be dropped:
    /// moving a thread's state costs a copy of it per thread.
    #[inline]
    pub(crate) fn thread_ref(
        &mut self,
        linear: u64,
        index: [u32; 3],
        status: u32,
        t: &mut ThreadState,
    ) {
        self.counts.add(&t.counts);
        self.thread_keeping_counts(linear, index, status, t);
    }

    /// [`TileResult::thread_ref`] leaving `t`'s counts in it, for a state that runs more
    /// threads and whose counts are added once at the end ([`ThreadState::reset`] keeps them).
    #[inline(always)]
    pub(crate) fn thread_keeping_counts(
        &mut self,
        linear: u64,
        index: [u32; 3],
        status: u32,
        t: &mut ThreadState,
    ) {
        self.dropped_prints += t.dropped_prints;
        // Most threads leave nothing but their counts: no more to do (and `linear`, needed
        // only below, is not computed).
        if t.prints.is_empty()
            && t.heat.is_none()
            && t.ray_tree.is_empty()
            && status == 0
            && t.error.is_none()
        {
            return;
        }
        if !t.prints.is_empty() {
            for (i, (shader, text)) in t.prints.drain(..).enumerate() {
                self.prints.push((
                    linear,
                    i as u32,
                    PrintLine {
                        index,
                        shader,
                        text,
                    },
                ));
            }
        }
        if let Some(h) = t.heat.take() {
            self.heat.push((linear, *h));
        }
        if !t.ray_tree.is_empty() {
            self.ray_tree = std::mem::take(&mut t.ray_tree);
        }
        if status != 0 || t.error.is_some() {
            self.failed += 1;
            if self.first_error.as_ref().is_none_or(|(l, ..)| linear < *l) {
                let msg = t
                    .error
                    .take()
                    .unwrap_or_else(|| format!("the shader returned fault code {status}"));
                self.first_error = Some((linear, index, msg, t.error_at));
            }
        }
    }

    pub(crate) fn merge(mut self, r: TileResult) -> TileResult {
        self.counts.add(&r.counts);
        self.packet_rays += r.packet_rays;
        self.failed += r.failed;
        self.prints.extend(r.prints);
        self.heat.extend(r.heat);
        if !r.ray_tree.is_empty() {
            self.ray_tree = r.ray_tree;
        }
        self.dropped_prints += r.dropped_prints;
        self.print_limit = self.print_limit.max(r.print_limit);
        self.trim_prints();
        if let Some(e) = r.first_error {
            if self.first_error.as_ref().is_none_or(|f| e.0 < f.0) {
                self.first_error = Some(e);
            }
        }
        self
    }

    /// Keeps the `print_limit` lines of the lowest threads, in order.
    pub(crate) fn trim_prints(&mut self) {
        if self.prints.len() > self.print_limit {
            self.prints.sort_by_key(|(l, i, _)| (*l, *i));
            self.dropped_prints += (self.prints.len() - self.print_limit) as u64;
            self.prints.truncate(self.print_limit);
        }
    }
}

/// Runs the launch shader for one thread: ray generation at `index`, or a compute thread whose
/// system values are `ids` (passed in the payload pointer).
pub(crate) fn run_thread<'a>(
    shared: &'a Shared<'a>,
    index: [u32; 3],
    ids: Option<&mut ComputeIds>,
    groupshared: *mut u8,
    group: Option<&GroupLink<'a>>,
) -> (u32, ThreadState) {
    let thread = RefCell::new(ThreadState::new(shared));
    let status = run_thread_in(shared, index, ids, groupshared, group, &thread);
    (status, thread.into_inner())
}

/// [`run_thread`] with the thread's state in the caller's `thread` (not moved: a copy of it per
/// thread was 85 instructions of `memcpy`, callgrind on samples/lambert).
#[inline(always)]
pub(crate) fn run_thread_in<'a>(
    shared: &'a Shared<'a>,
    index: [u32; 3],
    ids: Option<&mut ComputeIds>,
    groupshared: *mut u8,
    group: Option<&GroupLink<'a>>,
    thread: &RefCell<ThreadState>,
) -> u32 {
    let payload = ids.map_or(std::ptr::null_mut(), |i| i as *mut ComputeIds as *mut u8);
    let mut status = 0;
    let mut next = Some(index);
    run_threads_in(
        shared,
        groupshared,
        group,
        thread,
        payload,
        || next.take(),
        |_, s| status = s,
    );
    status
}

/// Runs the launch shader for the threads `next` gives, one after another, each with the same
/// invocation and context but for its index and a fresh loop budget (building them a thread
/// was 35 instructions of a Lambert pixel); `done` takes each thread's index and status.
#[inline(always)]
pub(crate) fn run_threads_in<'a>(
    shared: &'a Shared<'a>,
    groupshared: *mut u8,
    group: Option<&GroupLink<'a>>,
    thread: &RefCell<ThreadState>,
    payload: *mut u8,
    mut next: impl FnMut() -> Option<[u32; 3]>,
    mut done: impl FnMut([u32; 3], u32),
) {
    let budget = std::cell::Cell::new(shared.loop_limit);
    let mut inv = Inv {
        group: group.map_or(std::ptr::null(), |g| g as *const GroupLink),
        shared,
        thread,
        index: [0; 3],
        ray: std::ptr::null(),
        hit: std::ptr::null(),
        tlas: None,
        trace: std::ptr::null_mut(),
        shader: &shared.pipeline.raygen.name,
        callable_depth: 0,
        budget: budget.as_ptr(),
    };
    // The context and the host functions read the invocation through this pointer; it is
    // written through it too, between two threads.
    let inv_ptr: *mut Inv = &mut inv;
    let mut ctx = InvocationCtx {
        host: &HOST,
        resources: shared.descs,
        runtime: inv_ptr as *mut c_void,
        stage: shared.pipeline.raygen.stage as u32,
        depth: 0,
        statics: std::ptr::null_mut(),
        groupshared,
        loop_budget: budget.as_ptr(),
        dispatch_index: [0; 4],
        dispatch_dims: [shared.dims[0], shared.dims[1], shared.dims[2], 0],
        ray: [0; 8],
        hit: [0; 8],
    };
    while let Some(index) = next() {
        budget.set(shared.loop_limit);
        // SAFETY: `inv` outlives the loop, and no reference to it is held between threads.
        unsafe { (*inv_ptr).index = index };
        ctx.set_dispatch_index(index);
        let start = shared.heatmap.then(Instant::now);
        // SAFETY: the launch entry has the EntryFn ABI; a ray-generation shader takes no
        // payload and a compute shader reads its `ComputeIds` through it.
        let status = unsafe { (shared.pipeline.raygen.func)(&mut ctx, payload, std::ptr::null()) };
        if let (Some(start), Some(h)) = (start, thread.borrow_mut().heat.as_mut()) {
            h.time = start.elapsed();
        }
        done(index, status);
    }
}

pub(crate) fn run_tile(shared: &Shared, x0: u32, y0: u32, z: u32, tile: u32) -> TileResult {
    let mut r = TileResult {
        print_limit: shared.print_limit,
        ..TileResult::default()
    };
    let [w, h, _] = shared.dims;
    let linear = |d: [u32; 3]| (d[2] as u64 * h as u64 + d[1] as u64) * w as u64 + d[0] as u64;
    let reorder = shared.reorder;
    if shared.pipeline.raygen.waves || reorder {
        // Waves are consecutive threads of the tile, row by row; threads that reorder are
        // sorted in their wave, or in the tile.
        let mut threads: Vec<LaneThread> = Vec::new();
        for y in y0..(y0 + tile).min(h) {
            for x in x0..(x0 + tile).min(w) {
                threads.push(LaneThread {
                    index: [x, y, z],
                    ids: None,
                });
            }
        }
        let waves = shared.pipeline.raygen.waves;
        let size = if waves {
            shared.wave_size as usize
        } else {
            threads.len().max(1)
        };
        for wave in threads.chunks_mut(size) {
            if shared.stop.load(std::sync::atomic::Ordering::Relaxed) {
                return r;
            }
            let ws = waves.then_some(shared.wave_size);
            run_lanes(
                shared,
                wave,
                ws,
                true,
                reorder,
                std::ptr::null_mut(),
                &mut r,
                linear,
            );
        }
        return r;
    }
    if shared.packets {
        // Blocks of 4 × 2 pixels, row by row in the tile.
        let (x1, y1) = ((x0 + tile).min(w), (y0 + tile).min(h));
        let mut blocks = Vec::new();
        for by in (y0..y1).step_by(2) {
            for bx in (x0..x1).step_by(4) {
                let mut block = [[0u32; 3]; crate::group::PACKET];
                let mut n = 0;
                for y in by..(by + 2).min(y1) {
                    for x in bx..(bx + 4).min(x1) {
                        block[n] = [x, y, z];
                        n += 1;
                    }
                }
                blocks.push((block, n));
            }
        }
        crate::group::run_packets(shared, &blocks, &mut r, linear);
        return r;
    }
    for y in y0..(y0 + tile).min(h) {
        for x in x0..(x0 + tile).min(w) {
            if shared.stop.load(std::sync::atomic::Ordering::Relaxed) {
                return r;
            }
            let index = [x, y, z];
            let thread = RefCell::new(ThreadState::new(shared));
            let status = run_thread_in(shared, index, None, std::ptr::null_mut(), None, &thread);
            r.thread_ref(linear(index), index, status, &mut thread.borrow_mut());
        }
    }
    r
}

/// Runs one thread group of a compute dispatch with its own zeroed `groupshared` memory: its
/// threads one after another in `SV_GroupIndex` order, or, when the entry synchronises at
/// barriers, as coroutines that meet at each barrier.
pub(crate) fn run_group(shared: &Shared, group: [u32; 3]) -> TileResult {
    let mut r = TileResult {
        print_limit: shared.print_limit,
        ..TileResult::default()
    };
    if shared.stop.load(std::sync::atomic::Ordering::Relaxed) {
        return r;
    }
    let entry = &shared.pipeline.raygen;
    let n = entry.numthreads;
    let [gx, gy, _] = shared.dims;
    let (tw, th) = (gx as u64 * n[0] as u64, gy as u64 * n[1] as u64);
    let linear = |d: [u32; 3]| (d[2] as u64 * th + d[1] as u64) * tw + d[0] as u64;
    let mut threads = Vec::with_capacity((n[0] * n[1] * n[2]) as usize);
    for tz in 0..n[2] {
        for ty in 0..n[1] {
            for tx in 0..n[0] {
                let t = [tx, ty, tz];
                threads.push(ComputeIds {
                    dispatch_thread_id: std::array::from_fn(|i| group[i] * n[i] + t[i]),
                    group_id: group,
                    group_thread_id: t,
                    group_index: (tz * n[1] + ty) * n[0] + tx,
                });
            }
        }
    }
    // u64 words: every groupshared type is at most 8-byte aligned.
    let mut memory = vec![0u64; (entry.groupshared_size as usize).div_ceil(8)];
    let gs = if memory.is_empty() {
        std::ptr::null_mut()
    } else {
        memory.as_mut_ptr() as *mut u8
    };
    if entry.group_sync || entry.waves {
        let mut lanes: Vec<LaneThread> = threads
            .iter()
            .map(|ids| LaneThread {
                index: ids.dispatch_thread_id,
                ids: Some(*ids),
            })
            .collect();
        let ws = entry.waves.then_some(shared.wave_size);
        run_lanes(shared, &mut lanes, ws, false, false, gs, &mut r, linear);
        return r;
    }
    for ids in &mut threads {
        let d = ids.dispatch_thread_id;
        let thread = RefCell::new(ThreadState::new(shared));
        let status = run_thread_in(shared, d, Some(ids), gs, None, &thread);
        r.thread_ref(linear(d), d, status, &mut thread.borrow_mut());
    }
    r
}

/// Runs the pipeline's ray-generation shader once per grid point, in parallel over tiles; or,
/// when the pipeline launches a compute shader, `dims` thread groups of its `numthreads`
/// threads each, in parallel over groups.
///
/// Every thread runs to completion; when shaders fault, the error of the thread with the lowest
/// linear index is returned, so the report does not depend on scheduling.
pub fn dispatch(
    pipeline: &Pipeline,
    bindings: &mut Bindings,
    dims: [u32; 3],
    opts: &DispatchOptions,
) -> Result<DispatchStats, RuntimeError> {
    let start = Instant::now();
    let total = dims.iter().map(|d| *d as u64).product::<u64>();
    if pipeline.raygen.stage == Stage::Compute {
        if let Some(d) = dims.iter().find(|d| **d > MAX_GROUPS_PER_DIMENSION) {
            return Err(RuntimeError::Pipeline(format!(
                "the dispatch has {d} thread groups in one dimension; D3D12 allows at most {MAX_GROUPS_PER_DIMENSION}"
            )));
        }
    } else if total > MAX_GRID {
        return Err(RuntimeError::Pipeline(format!(
            "the dispatch grid {}×{}×{} has {total} threads; DXR allows at most 2^30",
            dims[0], dims[1], dims[2]
        )));
    }
    if !WAVE_SIZES.contains(&opts.wave_size) || !opts.wave_size.is_power_of_two() {
        return Err(RuntimeError::Pipeline(format!(
            "the wave size is {}; D3D's wave sizes are powers of two from 4 to 128",
            opts.wave_size
        )));
    }
    // `[WaveSize(min, max)]`: the dispatch's size when it is in range, else the nearest.
    let wave_size = pipeline
        .raygen
        .wave_size
        .map_or(opts.wave_size, |(lo, hi)| opts.wave_size.clamp(lo, hi));
    let descs = bindings.descriptors()?;
    // A record with local root arguments sees a copy of the descriptors with its own
    // constant buffers in place of the global ones.
    let with_local = |local: &[(u32, Vec<u8>)]| -> Option<Vec<ResourceDesc>> {
        if local.is_empty() {
            return None;
        }
        let mut d = descs.clone();
        for (slot, bytes) in local {
            // Entry 0 is the null descriptor.
            if let Some(e) = d.get_mut(*slot as usize + 1) {
                e.len = bytes.len() as u64;
                // Constant buffers are never written by generated code.
                e.data = bytes.as_ptr() as *mut u8;
                e.kind = dxr_abi::ResourceKind::ConstantBuffer as u32;
            }
        }
        Some(d)
    };
    let record_descs: Vec<Option<Vec<ResourceDesc>>> = pipeline
        .hit_groups
        .iter()
        .map(|g| g.as_ref().and_then(|g| with_local(&g.local)))
        .collect();
    let miss_descs: Vec<Option<Vec<ResourceDesc>>> = pipeline
        .miss
        .iter()
        .map(|r| r.as_ref().and_then(|r| with_local(&r.local)))
        .collect();
    let callable_descs: Vec<Option<Vec<ResourceDesc>>> = pipeline
        .callables
        .iter()
        .map(|r| r.as_ref().and_then(|r| with_local(&r.local)))
        .collect();
    let reorder = opts.reorder && pipeline.raygen.reorders;
    let shared = Shared {
        pipeline,
        bindings,
        record_descs: &record_descs,
        miss_descs: &miss_descs,
        callable_descs: &callable_descs,
        descs: descs[1..].as_ptr(),
        dims,
        print_limit: opts.print_limit,
        print_filter: opts.print_filter,
        trace: opts.trace,
        loop_limit: opts.loop_limit.max(1),
        panic_in: opts.panic_in,
        wave_size,
        visitor_traversal: opts.visitor_traversal,
        heatmap: opts.heatmap,
        reorder,
        packets: opts.packets
            && pipeline.raygen.traces
            && !pipeline.raygen.waves
            && !reorder
            && !opts.heatmap
            // Packets of many small instances walked slower than single rays (the instancing
            // sample: 0.82-0.90x), so only single-instance structures get them.
            && bindings.accels().all(|a| a.tlas().instances.len() <= 1)
            && packet_walk_available(),
        stop: std::sync::atomic::AtomicBool::new(false),
        counters: bindings
            .counters
            .iter()
            .map(|c| std::sync::atomic::AtomicU32::new(*c))
            .collect(),
    };
    let compute = pipeline.raygen.stage == Stage::Compute;
    let tile = opts.tile.max(1);
    let mut tiles = Vec::new();
    for z in (0..dims[2]).filter(|_| !compute) {
        for ty in (0..dims[1]).step_by(tile as usize) {
            for tx in (0..dims[0]).step_by(tile as usize) {
                tiles.push((tx, ty, z));
            }
        }
    }
    let threads = opts
        .threads
        .unwrap_or_else(|| {
            std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1)
        })
        .max(1);
    if threads > MAX_WORKERS {
        return Err(RuntimeError::Pipeline(format!(
            "{threads} worker threads requested; at most {MAX_WORKERS} (each reserves a {} MiB stack)",
            WORKER_STACK >> 20
        )));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .stack_size(WORKER_STACK)
        .build()
        .map_err(|e| RuntimeError::Pipeline(format!("cannot start worker threads: {e}")))?;
    let groups = if compute { total } else { 0 };
    let (shard, shards) = opts
        .shard
        .map_or((0, 1), |(i, n)| (i as u64, n.max(1) as u64));
    let tiles: Vec<(u32, u32, u32)> = tiles
        .into_iter()
        .enumerate()
        .filter(|(k, _)| *k as u64 % shards == shard)
        .map(|(_, t)| t)
        .collect();
    if let Some(p) = &opts.progress {
        p.total.store(
            if compute {
                // The groups g < groups with g ≡ shard (mod shards).
                (groups + shards - 1 - shard) / shards
            } else {
                tiles.len() as u64
            },
            std::sync::atomic::Ordering::Relaxed,
        );
    }
    let done = || {
        if let Some(p) = &opts.progress {
            p.done.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
    };
    let result: TileResult = pool.install(|| {
        if compute {
            let [gx, gy, _] = dims;
            (0..groups)
                .into_par_iter()
                .filter(|g| g % shards == shard)
                .map(|g| {
                    let group = [
                        (g % gx as u64) as u32,
                        (g / gx as u64 % gy as u64) as u32,
                        (g / (gx as u64 * gy as u64)) as u32,
                    ];
                    let r = run_group(&shared, group);
                    done();
                    r
                })
                .reduce(TileResult::default, TileResult::merge)
        } else {
            tiles
                .par_iter()
                .map(|&(x, y, z)| {
                    let r = run_tile(&shared, x, y, z, tile);
                    done();
                    r
                })
                .reduce(TileResult::default, TileResult::merge)
        }
    });
    drop(descs);
    let counters: Vec<u32> = shared
        .counters
        .iter()
        .map(|c| c.load(std::sync::atomic::Ordering::SeqCst))
        .collect();
    bindings.counters = counters;
    let mut result = result;
    result.print_limit = opts.print_limit;
    result.trim_prints();
    result.prints.sort_by_key(|(l, i, _)| (*l, *i));
    let prints = PrintLog {
        lines: result.prints.into_iter().map(|(_, _, p)| p).collect(),
        dropped: result.dropped_prints,
    };
    let mut heat = Vec::new();
    if opts.heatmap {
        let n = if compute {
            let n = pipeline.raygen.numthreads;
            total * (n[0] as u64 * n[1] as u64 * n[2] as u64)
        } else {
            total
        };
        heat = vec![Heat::default(); n as usize];
        for (i, h) in std::mem::take(&mut result.heat) {
            heat[i as usize] = h;
        }
    }
    if let Some((_, pixel, message, source)) = result.first_error {
        return Err(RuntimeError::Shader {
            message,
            source,
            pixel,
            failed_threads: result.failed,
            compute,
            prints,
        });
    }
    Ok(DispatchStats {
        threads,
        rays: result.counts.rays,
        invalid_rays: result.counts.invalid_rays,
        invalid_flag_rays: result.counts.invalid_flags,
        opaque_rays: result.counts.opaque_rays,
        reorders: result.counts.reorders,
        packet_rays: result.packet_rays,
        omm_resolved: result.counts.omm_resolved,
        any_hit_saved: result.counts.any_hit_saved,
        time: start.elapsed(),
        prints,
        heat,
        ray_tree: std::mem::take(&mut result.ray_tree),
    })
}

/// Whether the CPU runs the 8-ray packet walk (AVX2); without, packets would only reorder work.
fn packet_walk_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}
