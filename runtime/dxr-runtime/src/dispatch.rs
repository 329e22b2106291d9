//! `DispatchRays` and the host functions generated code calls.

use crate::{Bindings, Pipeline, RuntimeError, SourceOffset};
use corosensei::stack::DefaultStack;
use corosensei::{Coroutine, CoroutineResult, Yielder};
use dxr_abi::{
    ray_flags, ComputeIds, EntryPoint, Fault, HostTable, Intrinsic, InvocationCtx, ResourceDesc,
    Stage, TraceRayArgs,
};
use dxr_scene::{Decision, PreparedInstance, RayInput, Tlas};
use rayon::prelude::*;
use std::cell::{Cell, RefCell};
use std::ffi::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};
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
}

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
    /// Wall time of the dispatch.
    pub time: Duration,
    /// What the shaders printed.
    pub prints: PrintLog,
    /// Worker threads used.
    pub threads: usize,
}

/// Worker stacks are big enough for 31 nested TraceRay levels with large payloads.
const WORKER_STACK: usize = 64 << 20;

/// The largest grid DXR allows (width × height × depth).
const MAX_GRID: u64 = 1 << 30;

/// D3D12_CS_DISPATCH_MAX_THREAD_GROUPS_PER_DIMENSION.
const MAX_GROUPS_PER_DIMENSION: u32 = 65535;

pub(crate) struct Shared<'a> {
    pipeline: &'a Pipeline,
    pub(crate) bindings: &'a Bindings,
    descs: *const ResourceDesc,
    /// Per hit group, miss and callable record with local root arguments: the descriptors its
    /// shaders see.
    record_descs: &'a [Option<Vec<ResourceDesc>>],
    miss_descs: &'a [Option<Vec<ResourceDesc>>],
    callable_descs: &'a [Option<Vec<ResourceDesc>>],
    dims: [u32; 3],
    pub(crate) print_limit: usize,
    print_filter: Option<[u32; 3]>,
    trace: Option<[u32; 3]>,
    loop_limit: u64,
    /// Set when a thread ran out of loop budget: threads not yet started are skipped.
    stop: std::sync::atomic::AtomicBool,
    /// The structured buffers' hidden counters, by slot (copied back into the bindings).
    counters: Vec<std::sync::atomic::AtomicU32>,
}

// SAFETY: `descs` points at a descriptor array that outlives the dispatch and is only read.
unsafe impl Sync for Shared<'_> {}

/// Per ray-generation thread: the first error and counters.
#[derive(Default)]
pub(crate) struct ThreadState {
    error: Option<String>,
    /// Where in the source the error happened, when the runtime knows.
    error_at: Option<SourceOffset>,
    pub(crate) rays: u64,
    pub(crate) invalid_rays: u64,
    pub(crate) invalid_flags: u64,
    /// Inline ray queries, indexed by handle.
    pub(crate) queries: Vec<crate::ray_query::Query>,
    /// `printf` output: (shader, text), at most the dispatch's limit.
    prints: Vec<(String, String)>,
    /// Prints past the limit.
    dropped_prints: u64,
}

impl ThreadState {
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

#[derive(Clone, Copy)]
struct RayState {
    /// The world-space ray as passed to TraceRay.
    ray: RayInput,
    flags: u32,
}

/// A hit being considered (any-hit, intersection) or committed (closest-hit).
#[derive(Clone, Copy, Debug)]
struct HitInfo {
    t: f32,
    instance: u32,
    geometry: u32,
    primitive: u32,
    kind: u32,
    hit_group: u32,
    attrs: [u32; 8],
}

/// The running TraceRay, reachable from an intersection shader's ReportHit.
struct TraceState<'a> {
    args: &'a TraceRayArgs,
    payload: *mut u8,
    tlas: &'a Tlas,
    ray: RayInput,
    committed: Option<HitInfo>,
    tmax: f32,
    ended: bool,
    /// The procedural candidate whose intersection shader is running.
    candidate: Option<HitInfo>,
    /// Its opacity and any-hit shader.
    opaque: bool,
    any_hit: Option<&'a EntryPoint>,
    depth: u32,
}

/// One running shader invocation; `ctx.runtime` points at it.
pub(crate) struct Inv<'a> {
    pub(crate) shared: &'a Shared<'a>,
    pub(crate) thread: &'a RefCell<ThreadState>,
    index: [u32; 3],
    ray: Option<RayState>,
    hit: Option<HitInfo>,
    tlas: Option<&'a Tlas>,
    /// Set while an intersection shader runs.
    trace: *mut TraceState<'a>,
    shader: &'a str,
    callable_depth: u32,
    /// For a compute thread that runs as a coroutine of its group: how it meets the others at
    /// synchronising barriers (null otherwise).
    group: *const GroupLink<'a>,
}

/// A compute thread's part in its group's synchronisation (see [`run_group_synchronised`]).
pub(crate) struct GroupLink<'a> {
    /// Suspends the thread until every other thread of the group has reached a barrier too.
    yielder: &'a Yielder<(), ()>,
    /// Set when the group is being stopped: a waiting thread then returns at once.
    aborted: &'a Cell<bool>,
}

impl Inv<'_> {
    /// Whether this thread's pipeline events are logged (`DispatchOptions::trace`).
    pub(crate) fn traced(&self) -> bool {
        self.shared.trace == Some(self.index)
    }

    /// Adds a `trace` line, indented by TraceRay depth.
    pub(crate) fn trace_line(&self, depth: u32, text: String) {
        self.thread
            .borrow_mut()
            .trace(self.shared.print_limit, depth, text);
    }

    fn fail(&self, msg: String) -> u32 {
        let mut t = self.thread.borrow_mut();
        if t.error.is_none() {
            t.error = Some(msg);
        }
        Fault::Runtime as u32
    }
}

/// How deep CallShader may nest (it is not bounded by the recursion limit, but the native stack
/// is; DXR says overflowing the pipeline stack removes the device).
const MAX_CALLABLE_DEPTH: u32 = 64;

extern "C" fn host_math1(op: u32, x: f32) -> f32 {
    dxr_abi::MathOp::eval1(op, x)
}

extern "C" fn host_math2(op: u32, x: f32, y: f32) -> f32 {
    dxr_abi::MathOp::eval2(op, x, y)
}

static HOST: HostTable = HostTable {
    sysval: host_sysval,
    trace_ray: host_trace_ray,
    math1: host_math1,
    math2: host_math2,
    sample: host_sample,
    report_hit: host_report_hit,
    ignore_hit: host_ignore_hit,
    accept_hit_and_end_search: host_accept_hit_and_end_search,
    call_shader: host_call_shader,
    ray_query: host_ray_query,
    sample_layers: host_sample_layers,
    barrier: host_barrier,
    printf: host_printf,
    loop_limit: host_loop_limit,
    gather: host_gather,
    counter_add: host_counter_add,
};

unsafe extern "C" fn host_counter_add(
    ctx: *mut InvocationCtx,
    slot: u32,
    delta: u32,
    old: *mut u32,
) -> u32 {
    // SAFETY: generated code passes its ctx and a result word.
    let ctx = unsafe { &*ctx };
    let inv = unsafe { &*(ctx.runtime as *const Inv) };
    // Slot −1 (a resource-array index out of range) has no counter: nothing happens.
    let v = inv.shared.counters.get(slot as usize).map_or(0, |c| {
        c.fetch_add(delta, std::sync::atomic::Ordering::SeqCst)
    });
    unsafe { *old = v };
    0
}

/// The descriptors of a texture and a sampler slot.
///
/// # Safety
/// `ctx.resources` must cover both slots; slot −1 (a resource-array index out of range) is the
/// null descriptor in front of the array.
unsafe fn texture_and_sampler(
    ctx: &InvocationCtx,
    tex: u32,
    sampler: u32,
) -> (&ResourceDesc, &ResourceDesc) {
    unsafe {
        (
            &*ctx.resources.offset(tex as i32 as isize),
            &*ctx.resources.offset(sampler as i32 as isize),
        )
    }
}

/// `Texture2D.Gather*`: `channel` of the 2×2 texels bilinear filtering at (u, v) would blend
/// (level 0, the sampler's address modes; border texels read 0), in D3D's order (u0, v1),
/// (u1, v1), (u1, v0), (u0, v0). Missing components read 0, alpha 1.
unsafe extern "C" fn host_gather(
    ctx: *mut InvocationCtx,
    tex: u32,
    sampler: u32,
    u: f32,
    v: f32,
    channel: u32,
    out: *mut u32,
) -> u32 {
    catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: as in host_sample; `out` has room for four words.
        let ctx = unsafe { &*ctx };
        // SAFETY: the slots are the library's own.
        let (t, s) = unsafe { texture_and_sampler(ctx, tex, sampler) };
        let out = unsafe { std::slice::from_raw_parts_mut(out, 4) };
        let (w, h) = (t.width as i64, t.height as i64);
        let comps = (t.stride / 4).clamp(1, 4) as usize;
        let c = (channel as usize).min(3);
        if w == 0 || h == 0 || t.data.is_null() {
            out.copy_from_slice(&[0; 4]);
            return 0;
        }
        // SAFETY: the texture holds width × height texels of `comps` words on level 0.
        let texels =
            unsafe { std::slice::from_raw_parts(t.data as *const f32, (w * h) as usize * comps) };
        let fetch = |x: i64, y: i64| {
            texel(texels, comps, 0, (w, h), (s.height, s.depth), x, y)[c].to_bits()
        };
        let x0 = (u * w as f32 - 0.5).floor() as i64;
        let y0 = (v * h as f32 - 0.5).floor() as i64;
        out.copy_from_slice(&[
            fetch(x0, y0 + 1),
            fetch(x0 + 1, y0 + 1),
            fetch(x0 + 1, y0),
            fetch(x0, y0),
        ]);
        0
    }))
    .unwrap_or(Fault::Runtime as u32)
}

unsafe extern "C" fn host_loop_limit(ctx: *mut InvocationCtx, file: u32, offset: u32) -> u32 {
    // SAFETY: generated code passes its ctx, whose `runtime` is an `Inv`.
    let ctx = unsafe { &*ctx };
    let inv = unsafe { &*(ctx.runtime as *const Inv) };
    inv.shared
        .stop
        .store(true, std::sync::atomic::Ordering::Relaxed);
    let mut t = inv.thread.borrow_mut();
    if t.error.is_none() {
        t.error = Some(format!(
            "{} shader `{}`: a loop ran more than {} iterations in one call: an endless loop? (the limit is --loop-limit; the threads not yet started were skipped)",
            stage_of(ctx),
            inv.shader,
            inv.shared.loop_limit
        ));
        t.error_at = Some(SourceOffset { file, offset });
    }
    Fault::Runtime as u32
}

unsafe extern "C" fn host_printf(
    ctx: *mut InvocationCtx,
    format: *const u8,
    format_len: u32,
    args: *const u64,
    count: u32,
) -> u32 {
    catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: generated code passes its ctx, its format string (a data object of the
        // library) and a stack buffer of `count` words.
        let ctx = unsafe { &*ctx };
        let inv = unsafe { &*(ctx.runtime as *const Inv) };
        if let Err(s) = stage_allowed(ctx, inv, Intrinsic::Printf) {
            return s;
        }
        if inv.shared.print_filter.is_some_and(|f| f != inv.index) {
            return 0;
        }
        let mut t = inv.thread.borrow_mut();
        if t.prints.len() >= inv.shared.print_limit {
            t.dropped_prints += 1;
            return 0;
        }
        let (format, args) = unsafe {
            (
                std::slice::from_raw_parts(format, format_len as usize),
                std::slice::from_raw_parts(args, count as usize),
            )
        };
        // The compiler checked the format; it parses the same way here.
        let text = match std::str::from_utf8(format).map(dxr_abi::printf::parse) {
            Ok(Ok(pieces)) => dxr_abi::printf::format(&pieces, args),
            _ => String::from_utf8_lossy(format).into_owned(),
        };
        t.prints.push((inv.shader.to_string(), text));
        0
    }))
    .unwrap_or(Fault::Runtime as u32)
}

unsafe extern "C" fn host_barrier(ctx: *mut InvocationCtx, mode: u32) -> u32 {
    // SAFETY: generated code passes its ctx, whose `runtime` is an `Inv`.
    let ctx = unsafe { &*ctx };
    let inv = unsafe { &*(ctx.runtime as *const Inv) };
    // All barrier rows allow the same stages.
    if let Err(s) = stage_allowed(ctx, inv, Intrinsic::GroupMemoryBarrierWithGroupSync) {
        return s;
    }
    // A group's threads share one worker thread, so groupshared accesses need no fence; other
    // groups run in parallel on other workers, so buffer and texture accesses do.
    if mode & dxr_abi::barrier::DEVICE != 0 {
        std::sync::atomic::fence(std::sync::atomic::Ordering::SeqCst);
    }
    if mode & dxr_abi::barrier::SYNC == 0 {
        return 0;
    }
    // SAFETY: `group` is null or points at the link of the coroutine running this thread.
    let Some(link) = (unsafe { inv.group.as_ref() }) else {
        return inv.fail(
            "a `…WithGroupSync` barrier ran in a thread group that was not started for synchronisation (the entry point's `group_sync` is false)".into(),
        );
    };
    link.yielder.suspend(());
    if link.aborted.get() {
        return Fault::GroupAborted as u32;
    }
    0
}

unsafe extern "C" fn host_ray_query(
    ctx: *mut InvocationCtx,
    handle: u32,
    op: u32,
    args: *const u32,
    out: *mut u32,
) -> u32 {
    catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: generated code passes its ctx and two 12-word buffers on its stack.
        let ctx = unsafe { &mut *ctx };
        let inv = unsafe { &*(ctx.runtime as *const Inv) };
        if let Err(s) = stage_allowed(ctx, inv, Intrinsic::RayQuery) {
            return s;
        }
        let args = unsafe { &*(args as *const [u32; 12]) };
        let out = unsafe { &mut *(out as *mut [u32; 12]) };
        match crate::ray_query::call(inv, ctx.depth, handle, op, args, out) {
            Ok(()) => 0,
            Err(msg) => inv.fail(format!(
                "in {} shader `{}`: {msg}",
                stage_of(ctx),
                inv.shader
            )),
        }
    }))
    .unwrap_or(Fault::Runtime as u32)
}

/// Applies an address mode to an integer texel coordinate; `None` is the border (black).
fn address(mode: u32, x: i64, n: i64) -> Option<i64> {
    match mode {
        0 => Some(x.rem_euclid(n)),
        1 => Some(x.clamp(0, n - 1)),
        2 => {
            let m = x.rem_euclid(2 * n);
            Some(if m >= n { 2 * n - 1 - m } else { m })
        }
        _ => (0..n).contains(&x).then_some(x),
    }
}

/// Texel (x, y) of the layer starting at texel `base`, through the address modes: missing
/// components read (0, 0, 0, 1), border texels all 0. Words are copied as they are, so integer
/// texels keep their bits.
fn texel(
    texels: &[f32],
    comps: usize,
    base: usize,
    (w, h): (i64, i64),
    (mode_u, mode_v): (u32, u32),
    x: i64,
    y: i64,
) -> [f32; 4] {
    match (address(mode_u, x, w), address(mode_v, y, h)) {
        (Some(x), Some(y)) => {
            let mut c = [0.0, 0.0, 0.0, 1.0];
            let i = (base + (y * w + x) as usize) * comps;
            c[..comps].copy_from_slice(&texels[i..i + comps]);
            c
        }
        _ => [0.0; 4],
    }
}

/// Samples layer `layer` of a texture at `(u, v)` on level 0 (D3D11 §7.18.7: point picks
/// `floor(u·W)`, linear blends `floor(u·W − 0.5)` and its neighbour by the fraction), with the
/// sampler's filter and the given address modes. Missing components read (0, 0, 0, 1).
fn sample_layer(
    t: &ResourceDesc,
    linear: bool,
    (mode_u, mode_v): (u32, u32),
    layer: i64,
    u: f32,
    v: f32,
) -> [f32; 4] {
    let (w, h, d) = (t.width as i64, t.height as i64, t.depth.max(1) as i64);
    let comps = (t.stride / 4).clamp(1, 4) as usize;
    if w == 0 || h == 0 || t.data.is_null() || !(0..d).contains(&layer) {
        return [0.0, 0.0, 0.0, 1.0];
    }
    // SAFETY: the texture holds width × height × depth texels of `comps` words.
    let texels =
        unsafe { std::slice::from_raw_parts(t.data as *const f32, (w * h * d) as usize * comps) };
    let base = (layer * w * h) as usize;
    let fetch = |x: i64, y: i64| texel(texels, comps, base, (w, h), (mode_u, mode_v), x, y);
    let (fu, fv) = (u * w as f32, v * h as f32);
    if !linear {
        return fetch(fu.floor() as i64, fv.floor() as i64);
    }
    let (x, y) = (fu - 0.5, fv - 0.5);
    let (x0, y0) = (x.floor(), y.floor());
    let (ax, ay) = (x - x0, y - y0);
    let (x0, y0) = (x0 as i64, y0 as i64);
    let (c00, c10, c01, c11) = (
        fetch(x0, y0),
        fetch(x0 + 1, y0),
        fetch(x0, y0 + 1),
        fetch(x0 + 1, y0 + 1),
    );
    let mut out = [0.0; 4];
    for i in 0..4 {
        let top = c00[i] + ax * (c10[i] - c00[i]);
        let bottom = c01[i] + ax * (c11[i] - c01[i]);
        out[i] = top + ay * (bottom - top);
    }
    out
}

/// `Texture2D.SampleLevel` on level 0.
unsafe extern "C" fn host_sample(
    ctx: *mut InvocationCtx,
    tex: u32,
    sampler: u32,
    u: f32,
    v: f32,
    _lod: f32,
    out: *mut f32,
) -> u32 {
    catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: generated code passes its ctx, whose descriptor array covers every slot the
        // library declares, and room for four floats.
        let ctx = unsafe { &*ctx };
        // SAFETY: the slots are the library's own.
        let (t, s) = unsafe { texture_and_sampler(ctx, tex, sampler) };
        let out = unsafe { std::slice::from_raw_parts_mut(out, 4) };
        out.copy_from_slice(&sample_layer(t, s.width != 0, (s.height, s.depth), 0, u, v));
        0
    }))
    .unwrap_or(Fault::Runtime as u32)
}

/// The face of a cube map a direction points at, and its (u, v) there (D3D's cube layout:
/// faces +X, −X, +Y, −Y, +Z, −Z).
pub(crate) fn cube_face(d: [f32; 3]) -> (i64, f32, f32) {
    let [x, y, z] = d;
    let (ax, ay, az) = (x.abs(), y.abs(), z.abs());
    let (face, sc, tc, ma) = if ax >= ay && ax >= az {
        if x >= 0.0 {
            (0, -z, -y, ax)
        } else {
            (1, z, -y, ax)
        }
    } else if ay >= az {
        if y >= 0.0 {
            (2, x, z, ay)
        } else {
            (3, x, -z, ay)
        }
    } else if z >= 0.0 {
        (4, x, -y, az)
    } else {
        (5, -x, -y, az)
    };
    let ma = if ma > 0.0 { ma } else { 1.0 };
    (face, (sc / ma + 1.0) * 0.5, (tc / ma + 1.0) * 0.5)
}

/// `SampleLevel` on a 1D, 2D-array, 3D or cube texture ([`dxr_abi::TextureShape`] as `u32`),
/// level 0. Array slices are `round(w)` clamped to the array; 3D textures filter between
/// slices too, with the u address mode ([policy]: samplers have no w mode); cube faces are
/// sampled with clamped edges ([policy]: no filtering across faces).
unsafe extern "C" fn host_sample_layers(
    ctx: *mut InvocationCtx,
    tex: u32,
    sampler: u32,
    shape: u32,
    coords: *const f32,
    _lod: f32,
    out: *mut f32,
) -> u32 {
    catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: as for `host_sample`; `coords` points at four floats.
        let ctx = unsafe { &*ctx };
        // SAFETY: the slots are the library's own.
        let (t, s) = unsafe { texture_and_sampler(ctx, tex, sampler) };
        let c = unsafe { std::slice::from_raw_parts(coords, 4) };
        let out = unsafe { std::slice::from_raw_parts_mut(out, 4) };
        let linear = s.width != 0;
        let modes = (s.height, s.depth);
        let r = match shape {
            0 => sample_layer(t, linear, modes, 0, c[0], 0.5),
            1 => {
                let layer = (c[2].round() as i64).clamp(0, t.depth.max(1) as i64 - 1);
                sample_layer(t, linear, modes, layer, c[0], c[1])
            }
            2 => {
                let d = t.depth.max(1) as i64;
                let fz = c[2] * d as f32;
                let slice = |z: i64| address(s.height, z, d).unwrap_or(-1);
                if !linear {
                    sample_layer(t, false, modes, slice(fz.floor() as i64), c[0], c[1])
                } else {
                    let z = fz - 0.5;
                    let z0 = z.floor();
                    let a = z - z0;
                    let lo = sample_layer(t, true, modes, slice(z0 as i64), c[0], c[1]);
                    let hi = sample_layer(t, true, modes, slice(z0 as i64 + 1), c[0], c[1]);
                    std::array::from_fn(|i| lo[i] + a * (hi[i] - lo[i]))
                }
            }
            4 => {
                let layer = (c[1].round() as i64).clamp(0, t.depth.max(1) as i64 - 1);
                sample_layer(t, linear, modes, layer, c[0], 0.5)
            }
            _ => {
                // A cube, or cube `round(c[3])` of an array.
                let cubes = (t.depth / 6).max(1) as i64;
                let cube = if shape == 5 {
                    (c[3].round() as i64).clamp(0, cubes - 1)
                } else {
                    0
                };
                let (face, u, v) = cube_face([c[0], c[1], c[2]]);
                sample_layer(t, linear, (1, 1), cube * 6 + face, u, v)
            }
        };
        out.copy_from_slice(&r);
        0
    }))
    .unwrap_or(Fault::Runtime as u32)
}

fn stage_of(ctx: &InvocationCtx) -> Stage {
    Stage::from_u32(ctx.stage).unwrap_or(Stage::RayGeneration)
}

/// Checks the intrinsic table for a call from `ctx`'s stage (the runtime half of the stage rules).
fn stage_allowed(ctx: &InvocationCtx, inv: &Inv, intrinsic: Intrinsic) -> Result<(), u32> {
    let stage = stage_of(ctx);
    let info = intrinsic.info();
    if info.stages.contains(stage) {
        return Ok(());
    }
    inv.fail(format!(
        "`{}` was called from {stage} shader `{}`, where DXR does not allow it",
        info.name, inv.shader
    ));
    Err(Fault::StageViolation as u32)
}

unsafe extern "C" fn host_sysval(ctx: *mut InvocationCtx, idx: u32, out: *mut u32) -> u32 {
    catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: generated code passes the ctx it was given, whose `runtime` is an `Inv`.
        let ctx = unsafe { &mut *ctx };
        let inv = unsafe { &*(ctx.runtime as *const Inv) };
        let Some(intrinsic) = Intrinsic::from_u32(idx) else {
            return inv.fail(format!("the shader asked for system value #{idx}, which the intrinsic table does not have (a compiler bug)"));
        };
        if let Err(s) = stage_allowed(ctx, inv, intrinsic) {
            return s;
        }
        let info = intrinsic.info();
        let words = sysval_words(ctx, inv, intrinsic);
        match words {
            Some(w) => {
                // SAFETY: generated code provides room for `info.returns.words()` words.
                let out = unsafe { std::slice::from_raw_parts_mut(out, info.returns.words()) };
                out.copy_from_slice(&w[..info.returns.words()]);
                0
            }
            None => inv.fail(format!("`{}` has no value in this invocation", info.name)),
        }
    }))
    .unwrap_or(Fault::Runtime as u32)
}

fn f(v: f32) -> u32 {
    v.to_bits()
}

/// Writes a 3×4 matrix as 12 words, row-major or (for the 4x3 forms) transposed.
#[allow(clippy::needless_range_loop)] // matrix index arithmetic
pub(crate) fn put_matrix(w: &mut [u32; 12], m: &[[f32; 4]; 3], transpose: bool) {
    for r in 0..3 {
        for c in 0..4 {
            let i = if transpose { c * 3 + r } else { r * 4 + c };
            w[i] = m[r][c].to_bits();
        }
    }
}

fn sysval_words(ctx: &InvocationCtx, inv: &Inv, sv: Intrinsic) -> Option<[u32; 12]> {
    use Intrinsic as I;
    let mut w = [0u32; 12];
    let stage = stage_of(ctx);
    let ray = inv.ray;
    let hit = inv.hit;
    let put3 = |w: &mut [u32; 12], v: [u32; 3]| w[..3].copy_from_slice(&v);
    let instance =
        || -> Option<&PreparedInstance> { Some(&inv.tlas?.instances[hit?.instance as usize]) };
    match sv {
        I::DispatchRaysIndex => put3(&mut w, inv.index),
        I::DispatchRaysDimensions => put3(&mut w, inv.shared.dims),
        I::WorldRayOrigin => put3(&mut w, ray?.ray.origin.map(f)),
        I::WorldRayDirection => put3(&mut w, ray?.ray.direction.map(f)),
        I::ObjectRayOrigin | I::ObjectRayDirection => {
            let o = inv.tlas?.object_ray(hit?.instance, &ray?.ray);
            put3(
                &mut w,
                if sv == I::ObjectRayOrigin {
                    o.origin
                } else {
                    o.direction
                }
                .map(f),
            );
        }
        I::RayTMin => w[0] = f(ray?.ray.tmin),
        I::RayTCurrent => {
            w[0] = f(match stage {
                Stage::Miss => ray?.ray.tmax,
                // The closest committed t so far (it changes as ReportHit commits).
                // SAFETY: `trace` is set only while the TraceRay that owns it is running.
                Stage::Intersection if !inv.trace.is_null() => unsafe { (*inv.trace).tmax },
                _ => hit?.t,
            })
        }
        I::RayFlags => w[0] = ray?.flags,
        I::InstanceIndex => w[0] = hit?.instance,
        I::InstanceID => w[0] = instance()?.desc.id & 0xFF_FFFF,
        I::GeometryIndex => w[0] = hit?.geometry,
        I::PrimitiveIndex => w[0] = hit?.primitive,
        I::HitKind => w[0] = hit?.kind,
        I::ObjectToWorld3x4 | I::ObjectToWorld => {
            put_matrix(&mut w, &instance()?.desc.transform, false)
        }
        I::ObjectToWorld4x3 => put_matrix(&mut w, &instance()?.desc.transform, true),
        I::WorldToObject3x4 | I::WorldToObject => {
            put_matrix(&mut w, &instance()?.world_to_object, false)
        }
        I::WorldToObject4x3 => put_matrix(&mut w, &instance()?.world_to_object, true),
        // Not system values: they have host functions of their own.
        I::TraceRay
        | I::ReportHit
        | I::IgnoreHit
        | I::AcceptHitAndEndSearch
        | I::CallShader
        | I::RayQuery
        | I::Printf
        | I::Groupshared
        | I::GroupMemoryBarrier
        | I::GroupMemoryBarrierWithGroupSync
        | I::DeviceMemoryBarrier
        | I::DeviceMemoryBarrierWithGroupSync
        | I::AllMemoryBarrier
        | I::AllMemoryBarrierWithGroupSync => return None,
    }
    Some(w)
}

unsafe extern "C" fn host_trace_ray(
    ctx: *mut InvocationCtx,
    args: *const TraceRayArgs,
    payload: *mut u8,
) -> u32 {
    catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: generated code passes its ctx and a TraceRayArgs it wrote on its stack.
        let ctx = unsafe { &mut *ctx };
        let inv = unsafe { &*(ctx.runtime as *const Inv) };
        let args = unsafe { &*args };
        if let Err(s) = stage_allowed(ctx, inv, Intrinsic::TraceRay) {
            return s;
        }
        trace_ray(ctx, inv, args, payload)
    }))
    .unwrap_or(Fault::Runtime as u32)
}

/// Instance flags (fact sheet §3.4).
const INSTANCE_CULL_DISABLE: u32 = 0x1;
const INSTANCE_FRONT_CCW: u32 = 0x2;
const INSTANCE_FORCE_OPAQUE: u32 = 0x4;
const INSTANCE_FORCE_NON_OPAQUE: u32 = 0x8;

/// A candidate that the ray's flags do not cull: its opacity and, for a triangle, whether it
/// faces the ray once the instance flags are applied (false for procedural primitives).
pub(crate) struct Survivor {
    pub opaque: bool,
    pub front: bool,
}

/// Opacity and culling shared by TraceRay and RayQuery (fact sheet §5.6, §5.7); `facing` is a
/// triangle's object-space front-face test, `None` for a procedural primitive.
pub(crate) fn cull(
    inst: &dxr_scene::Instance,
    geometry_opaque: bool,
    facing: Option<bool>,
    flags: u32,
) -> Option<Survivor> {
    let opaque = is_opaque(geometry_opaque, inst.flags, flags);
    if (opaque && flags & ray_flags::CULL_OPAQUE != 0)
        || (!opaque && flags & ray_flags::CULL_NON_OPAQUE != 0)
    {
        return None;
    }
    let front = match facing {
        Some(f) => f ^ (inst.flags & INSTANCE_FRONT_CCW != 0),
        None => false,
    };
    if facing.is_some()
        && inst.flags & INSTANCE_CULL_DISABLE == 0
        && ((!front && flags & ray_flags::CULL_BACK_FACING_TRIANGLES != 0)
            || (front && flags & ray_flags::CULL_FRONT_FACING_TRIANGLES != 0))
    {
        return None;
    }
    Some(Survivor { opaque, front })
}

/// Opacity in the order of fact sheet §5.6: geometry, then instance, then ray flags.
fn is_opaque(geometry_opaque: bool, instance_flags: u32, ray: u32) -> bool {
    let mut opaque = geometry_opaque;
    // [policy] FORCE_OPAQUE wins over FORCE_NON_OPAQUE on one instance (as AMD's GPURT).
    if instance_flags & INSTANCE_FORCE_OPAQUE != 0 {
        opaque = true;
    } else if instance_flags & INSTANCE_FORCE_NON_OPAQUE != 0 {
        opaque = false;
    }
    if ray & ray_flags::FORCE_OPAQUE != 0 {
        opaque = true;
    } else if ray & ray_flags::FORCE_NON_OPAQUE != 0 {
        opaque = false;
    }
    opaque
}

/// Runs one shader for the TraceRay (or CallShader) of `ctx`.
#[allow(clippy::too_many_arguments)]
fn invoke<'a>(
    inv: &Inv<'a>,
    entry: &'a EntryPoint,
    stage: Stage,
    depth: u32,
    ray: Option<RayState>,
    hit: Option<HitInfo>,
    trace: *mut TraceState<'a>,
    payload: *mut u8,
    callable_depth: u32,
    record: u32,
) -> u32 {
    let attrs: [u32; 8] = hit.map(|h| h.attrs).unwrap_or_default();
    // Shaders see their record's local constant buffers over the global bindings: hit-group
    // shaders by the hit's group, miss and callable shaders by `record`, their table index.
    let table = match (stage, hit) {
        (Stage::AnyHit | Stage::ClosestHit | Stage::Intersection, Some(h)) => {
            Some((inv.shared.record_descs, h.hit_group))
        }
        (Stage::Miss, _) => Some((inv.shared.miss_descs, record)),
        (Stage::Callable, _) => Some((inv.shared.callable_descs, record)),
        _ => None,
    };
    let resources = table
        .and_then(|(t, i)| t.get(i as usize))
        .and_then(|d| d.as_ref())
        .map_or(inv.shared.descs, |d| d[1..].as_ptr());
    let child = Inv {
        group: std::ptr::null(),
        shared: inv.shared,
        thread: inv.thread,
        index: inv.index,
        ray,
        hit,
        tlas: inv.tlas,
        trace,
        shader: &entry.name,
        callable_depth,
    };
    let mut cctx = InvocationCtx {
        host: &HOST,
        resources,
        runtime: &child as *const Inv as *mut c_void,
        stage: stage as u32,
        depth,
        statics: std::ptr::null_mut(),
        groupshared: std::ptr::null_mut(),
        loop_limit: inv.shared.loop_limit,
        dispatch_index: [inv.index[0], inv.index[1], inv.index[2], 0],
        dispatch_dims: [
            inv.shared.dims[0],
            inv.shared.dims[1],
            inv.shared.dims[2],
            0,
        ],
    };
    // SAFETY: `entry.func` has the EntryFn ABI; payload and attributes outlive the call.
    unsafe { (entry.func)(&mut cctx, payload, attrs.as_ptr() as *const u8) }
}

fn check_payload(
    inv: &Inv,
    entry: &EntryPoint,
    stage: Stage,
    size: u32,
    type_id: u32,
    what: &str,
) -> Result<(), u32> {
    if let Some(p) = &entry.payload {
        if p.type_id != type_id || p.size != size {
            return Err(inv.fail(format!(
                "{what} passes a {size}-byte {}, but {stage} shader `{}` takes `{}` ({} bytes): the types must match",
                if what == "CallShader" { "parameter" } else { "payload" },
                entry.name,
                p.name,
                p.size
            )));
        }
    }
    Ok(())
}

/// What an any-hit shader decided.
enum AnyHit {
    Accept,
    Ignore,
    AcceptAndEnd,
    Fault(u32),
}

impl AnyHit {
    fn describe(&self) -> &'static str {
        match self {
            AnyHit::Accept => "accepted",
            AnyHit::Ignore => "IgnoreHit",
            AnyHit::AcceptAndEnd => "AcceptHitAndEndSearch",
            AnyHit::Fault(_) => "faulted",
        }
    }
}

/// Runs the any-hit shader on `hit`; its decision goes to the trace at `indent`.
fn run_any_hit<'a>(
    inv: &Inv<'a>,
    st: &TraceState<'a>,
    ah: &'a EntryPoint,
    hit: HitInfo,
    indent: u32,
) -> AnyHit {
    let r = any_hit_decision(inv, st, ah, hit);
    if inv.traced() {
        inv.trace_line(indent, format!("any-hit `{}`: {}", ah.name, r.describe()));
    }
    r
}

fn any_hit_decision<'a>(
    inv: &Inv<'a>,
    st: &TraceState<'a>,
    ah: &'a EntryPoint,
    hit: HitInfo,
) -> AnyHit {
    if let Err(s) = check_payload(
        inv,
        ah,
        Stage::AnyHit,
        st.args.payload_size,
        st.args.payload_type,
        "TraceRay",
    ) {
        return AnyHit::Fault(s);
    }
    let ray = Some(RayState {
        ray: st.ray,
        flags: st.args.ray_flags,
    });
    match invoke(
        inv,
        ah,
        Stage::AnyHit,
        st.depth,
        ray,
        Some(hit),
        std::ptr::null_mut(),
        st.payload,
        inv.callable_depth,
        hit.hit_group,
    ) {
        0 => AnyHit::Accept,
        s if s == Fault::IgnoreHit as u32 => AnyHit::Ignore,
        s if s == Fault::AcceptHitAndEndSearch as u32 => AnyHit::AcceptAndEnd,
        s => AnyHit::Fault(s),
    }
}

/// Commits a hit: it becomes the closest, and ACCEPT_FIRST_HIT_AND_END_SEARCH ends the search.
fn commit(st: &mut TraceState, hit: HitInfo) -> Decision {
    st.committed = Some(hit);
    st.tmax = hit.t;
    if st.args.ray_flags & ray_flags::ACCEPT_FIRST_HIT_AND_END_SEARCH != 0 {
        st.ended = true;
        return Decision::End;
    }
    Decision::Commit(hit.t)
}

fn trace_ray(ctx: &InvocationCtx, inv: &Inv, args: &TraceRayArgs, payload: *mut u8) -> u32 {
    // Two instances, so that the untraced one (every thread but one) carries no trace code.
    if inv.traced() {
        trace_ray_as::<true>(ctx, inv, args, payload)
    } else {
        trace_ray_as::<false>(ctx, inv, args, payload)
    }
}

fn trace_ray_as<const TRACED: bool>(
    ctx: &InvocationCtx,
    inv: &Inv,
    args: &TraceRayArgs,
    payload: *mut u8,
) -> u32 {
    let shared = inv.shared;
    let pipeline = shared.pipeline;
    if ctx.depth >= pipeline.max_recursion_depth {
        return inv.fail(format!(
            "TraceRay from {} shader `{}` at recursion depth {} exceeds the pipeline's MaxTraceRecursionDepth of {} (device removed)",
            stage_of(ctx),
            inv.shader,
            ctx.depth,
            pipeline.max_recursion_depth
        ));
    }
    let ray = RayInput {
        origin: args.ray.origin,
        direction: args.ray.direction,
        tmin: args.ray.tmin,
        tmax: args.ray.tmax,
    };
    let flags = args.ray_flags;
    {
        let mut t = inv.thread.borrow_mut();
        t.rays += 1;
        if ray_flags::invalid_combination(flags).is_some() {
            t.invalid_flags += 1;
        }
    }
    let accel = shared.bindings.accel(args.accel_slot);
    let valid = ray.is_valid();
    if !valid {
        // [policy] NaN components or an invalid extent: a miss-only ray, counted for a warning.
        inv.thread.borrow_mut().invalid_rays += 1;
    }
    let depth = ctx.depth + 1;
    let traced = TRACED;
    if traced {
        let v = |v: [f32; 3]| format!("({}, {}, {})", v[0], v[1], v[2]);
        inv.trace_line(
            depth - 1,
            format!(
                "TraceRay from {} `{}` (depth {depth}): origin {} direction {} t [{}, {}] flags {flags:#x} mask {:#04x} hit groups {} + {}×geometry + instance, miss {}",
                stage_of(ctx),
                inv.shader,
                v(ray.origin),
                v(ray.direction),
                ray.tmin,
                ray.tmax,
                args.instance_mask & 0xFF,
                args.ray_contribution & 0xF,
                args.geometry_multiplier & 0xF,
                args.miss_index & 0xFFFF
            ),
        );
        if !valid {
            inv.trace_line(depth, "invalid ray (NaN or bad extent): a miss".into());
        } else if accel.is_none() {
            inv.trace_line(depth, "no acceleration structure bound: a miss".into());
        }
    }
    let mut fault: Option<u32> = None;
    let mut committed = None;
    if let (Some(accel), true) = (accel, valid) {
        let tlas = &accel.tlas;
        let mut st = TraceState {
            args,
            payload,
            tlas,
            ray,
            committed: None,
            tmax: ray.tmax,
            ended: false,
            candidate: None,
            opaque: true,
            any_hit: None,
            depth,
        };
        let st_ptr: *mut TraceState = &mut st;
        let inv_t = Inv {
            group: std::ptr::null(),
            shared: inv.shared,
            thread: inv.thread,
            index: inv.index,
            ray: inv.ray,
            hit: inv.hit,
            tlas: Some(tlas),
            trace: std::ptr::null_mut(),
            shader: inv.shader,
            callable_depth: inv.callable_depth,
        };
        let skip_tri = flags & ray_flags::SKIP_TRIANGLES != 0;
        let skip_box = flags & ray_flags::SKIP_PROCEDURAL_PRIMITIVES != 0;
        tlas.traverse(
            &ray,
            args.instance_mask,
            skip_tri,
            skip_box,
            &mut |c, _oray| {
                if fault.is_some() {
                    return Decision::End;
                }
                let inst = &tlas.instances[c.instance as usize].desc;
                let Some(blas) = &inst.blas else {
                    return Decision::Ignore;
                };
                let geom = &blas.geometries[c.geometry as usize];
                // RayContribution + Multiplier × GeometryIndex + InstanceContribution (§4).
                let hg = (args.ray_contribution & 0xF)
                    + (args.geometry_multiplier & 0xF) * c.geometry
                    + (inst.contribution & 0xFF_FFFF);
                let Some(group) = pipeline.hit_groups.get(hg as usize) else {
                    fault = Some(inv.fail(format!(
                        "hit group index {hg} is outside the hit group table ({} records)",
                        pipeline.hit_groups.len()
                    )));
                    return Decision::End;
                };
                let survivor = cull(inst, geom.opaque, c.triangle.map(|t| t.2), flags);
                if traced {
                    let what = match c.triangle {
                        Some((t, bary, _)) => {
                            format!("triangle t={t} barycentrics ({}, {})", bary[0], bary[1])
                        }
                        None => "procedural box".into(),
                    };
                    let fate = match &survivor {
                        None => "culled by the flags".to_string(),
                        Some(s) => format!(
                            "{}{}, hit group {hg}",
                            if c.triangle.is_some() {
                                if s.front {
                                    "front-facing, "
                                } else {
                                    "back-facing, "
                                }
                            } else {
                                ""
                            },
                            if s.opaque { "opaque" } else { "non-opaque" }
                        ),
                    };
                    inv.trace_line(
                        depth,
                        format!(
                            "candidate: instance {} geometry {} primitive {}: {what}: {fate}",
                            c.instance, c.geometry, c.primitive
                        ),
                    );
                }
                let Some(Survivor { opaque, front }) = survivor else {
                    return Decision::Ignore;
                };
                let mut hit = HitInfo {
                    t: 0.0,
                    instance: c.instance,
                    geometry: c.geometry,
                    primitive: c.primitive,
                    kind: 0,
                    hit_group: hg,
                    attrs: [0; 8],
                };
                match c.triangle {
                    Some((t, bary, _)) => {
                        hit.t = t;
                        hit.kind = if front {
                            dxr_abi::hit_kind::TRIANGLE_FRONT_FACE
                        } else {
                            dxr_abi::hit_kind::TRIANGLE_BACK_FACE
                        };
                        hit.attrs[0] = bary[0].to_bits();
                        hit.attrs[1] = bary[1].to_bits();
                        // A null hit group acts as opaque with no shaders.
                        let ah = group.as_ref().and_then(|g| g.any_hit.as_ref());
                        // SAFETY: `st_ptr` points at `st`, alive for the whole traversal.
                        let st = unsafe { &mut *st_ptr };
                        match ah {
                            Some(ah) if !opaque => {
                                match run_any_hit(&inv_t, st, ah, hit, depth + 1) {
                                    AnyHit::Accept => commit(st, hit),
                                    AnyHit::Ignore => Decision::Ignore,
                                    AnyHit::AcceptAndEnd => {
                                        commit(st, hit);
                                        st.ended = true;
                                        Decision::End
                                    }
                                    AnyHit::Fault(s) => {
                                        fault = Some(s);
                                        Decision::End
                                    }
                                }
                            }
                            _ => {
                                if traced {
                                    inv.trace_line(depth + 1, "committed".into());
                                }
                                commit(st, hit)
                            }
                        }
                    }
                    None => {
                        // A procedural primitive: its intersection shader decides (a null hit group
                        // has none, so the box can never be hit).
                        let Some(is) = group.as_ref().and_then(|g| g.intersection.as_ref()) else {
                            if traced {
                                inv.trace_line(
                                    depth + 1,
                                    "no intersection shader: never hit".into(),
                                );
                            }
                            return Decision::Ignore;
                        };
                        if traced {
                            inv.trace_line(depth + 1, format!("intersection `{}`", is.name));
                        }
                        let before = {
                            // SAFETY: as above; the reference ends before the shader runs.
                            let st = unsafe { &mut *st_ptr };
                            st.candidate = Some(hit);
                            st.opaque = opaque;
                            st.any_hit = group.as_ref().and_then(|g| g.any_hit.as_ref());
                            hit.t = st.tmax;
                            st.committed.map(|h| h.t)
                        };
                        let r = Some(RayState { ray, flags });
                        let status = invoke(
                            &inv_t,
                            is,
                            Stage::Intersection,
                            depth,
                            r,
                            Some(hit),
                            st_ptr,
                            std::ptr::null_mut(),
                            inv.callable_depth,
                            hit.hit_group,
                        );
                        // SAFETY: the shader has returned; nothing else refers to `st`.
                        let st = unsafe { &mut *st_ptr };
                        st.candidate = None;
                        if status != 0 && status != Fault::EndSearch as u32 {
                            fault = Some(status);
                            return Decision::End;
                        }
                        if st.ended {
                            return Decision::End;
                        }
                        match st.committed {
                            Some(h) if Some(h.t) != before || before.is_none() => {
                                Decision::Commit(h.t)
                            }
                            _ => Decision::Ignore,
                        }
                    }
                }
            },
        );
        if let Some(f) = fault {
            return f;
        }
        committed = st.committed;
    }
    let state = RayState { ray, flags };
    let (entry, stage, record) = match committed {
        Some(h) => {
            if traced {
                inv.trace_line(
                    depth,
                    format!(
                        "closest hit: instance {} geometry {} primitive {} t={} hit kind {} hit group {}",
                        h.instance, h.geometry, h.primitive, h.t, h.kind, h.hit_group
                    ),
                );
            }
            if flags & ray_flags::SKIP_CLOSEST_HIT_SHADER != 0 {
                if traced {
                    inv.trace_line(
                        depth,
                        "SKIP_CLOSEST_HIT_SHADER: no closest-hit shader runs".into(),
                    );
                }
                return 0;
            }
            let ch = pipeline
                .hit_groups
                .get(h.hit_group as usize)
                .and_then(|g| g.as_ref())
                .and_then(|g| g.closest_hit.as_ref());
            (ch, Stage::ClosestHit, h.hit_group)
        }
        None => {
            let index = (args.miss_index & 0xFFFF) as usize;
            let Some(miss) = pipeline.miss.get(index) else {
                return inv.fail(format!(
                    "miss shader index {index} is outside the miss shader table ({} records)",
                    pipeline.miss.len()
                ));
            };
            (miss.as_ref().map(|r| &r.entry), Stage::Miss, index as u32)
        }
    };
    let Some(entry) = entry else {
        if traced {
            inv.trace_line(
                depth,
                format!("{stage} record {record} is null: no shader runs"),
            );
        }
        return 0; // a null record: no shader runs
    };
    if traced {
        inv.trace_line(depth, format!("{stage} `{}` (record {record})", entry.name));
    }
    if let Err(s) = check_payload(
        inv,
        entry,
        stage,
        args.payload_size,
        args.payload_type,
        "TraceRay",
    ) {
        return s;
    }
    let child_inv = Inv {
        group: std::ptr::null(),
        shared: inv.shared,
        thread: inv.thread,
        index: inv.index,
        ray: inv.ray,
        hit: inv.hit,
        tlas: accel.map(|a| &a.tlas),
        trace: std::ptr::null_mut(),
        shader: inv.shader,
        callable_depth: inv.callable_depth,
    };
    let status = invoke(
        &child_inv,
        entry,
        stage,
        depth,
        Some(state),
        committed,
        std::ptr::null_mut(),
        payload,
        inv.callable_depth,
        record,
    );
    if traced && status == 0 {
        // SAFETY: the payload is the caller's `payload_size`-byte struct.
        let words = unsafe {
            std::slice::from_raw_parts(payload as *const u32, args.payload_size as usize / 4)
        };
        inv.trace_line(
            depth,
            format!("payload after {stage}: {}", describe_words(words)),
        );
    }
    status
}

/// Payload words for the trace (it does not know the struct's fields): each in hex, after the
/// float it is when its exponent is a normal float's, else the integer; at most 16.
fn describe_words(words: &[u32]) -> String {
    let mut s: Vec<String> = words
        .iter()
        .take(16)
        .map(|&w| {
            let exponent = (w >> 23) & 0xFF;
            if (1..255).contains(&exponent) {
                format!("{} ({w:#010x})", f32::from_bits(w))
            } else {
                format!("{w} ({w:#010x})")
            }
        })
        .collect();
    if words.len() > 16 {
        s.push(format!("… {} more words", words.len() - 16));
    }
    s.join(", ")
}

unsafe extern "C" fn host_report_hit(
    ctx: *mut InvocationCtx,
    t: f32,
    kind: u32,
    attrs: *const u8,
    attr_size: u32,
    accepted: *mut u32,
) -> u32 {
    catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: generated code passes its ctx, an attribute struct of `attr_size` bytes and a
        // result word.
        let ctx = unsafe { &*ctx };
        let inv = unsafe { &*(ctx.runtime as *const Inv) };
        if let Err(s) = stage_allowed(ctx, inv, Intrinsic::ReportHit) {
            return s;
        }
        unsafe { *accepted = 0 };
        if inv.trace.is_null() {
            return inv.fail("ReportHit outside of a TraceRay".into());
        }
        // SAFETY: set by the TraceRay that runs this intersection shader.
        let st = unsafe { &mut *inv.trace };
        let Some(mut hit) = st.candidate else {
            return inv.fail("ReportHit without a procedural candidate".into());
        };
        if kind > 127 {
            return inv.fail(format!(
                "ReportHit with hit kind {kind}: user hit kinds are 0 to 127"
            ));
        }
        // Procedural extents are inclusive (§5.5); out-of-range hits are rejected before any-hit.
        let traced = inv.traced();
        if t < st.ray.tmin || t > st.tmax || t.is_nan() {
            if traced {
                inv.trace_line(st.depth + 1, format!("ReportHit(t={t}, kind {kind}): outside [{}, {}], rejected", st.ray.tmin, st.tmax));
            }
            return 0;
        }
        if traced {
            inv.trace_line(st.depth + 1, format!("ReportHit(t={t}, kind {kind})"));
        }
        // The hit group's shaders must take the struct the intersection shader reports.
        let group = inv.shared.pipeline.hit_groups.get(hit.hit_group as usize);
        let taker = group.and_then(|g| g.as_ref()).and_then(|g| {
            [&g.closest_hit, &g.any_hit]
                .into_iter()
                .flatten()
                .find_map(|e| e.attributes.as_ref().map(|a| (e, a)))
        });
        if let Some((e, a)) = taker {
            if a.size != attr_size {
                return inv.fail(format!(
                    "intersection shader `{}` reports {attr_size}-byte attributes, but {} shader `{}` takes `{}` ({} bytes)",
                    inv.shader, e.stage, e.name, a.name, a.size
                ));
            }
        }
        hit.t = t;
        hit.kind = kind;
        let n = (attr_size as usize).min(32) / 4;
        let src = unsafe { std::slice::from_raw_parts(attrs as *const u32, n) };
        hit.attrs = [0; 8];
        hit.attrs[..n].copy_from_slice(src);
        let inv_t = Inv {
            group: std::ptr::null(),
                shared: inv.shared,
            thread: inv.thread,
            index: inv.index,
            ray: inv.ray,
            hit: inv.hit,
            tlas: Some(st.tlas),
            trace: std::ptr::null_mut(),
            shader: inv.shader,
            callable_depth: inv.callable_depth,
        };
        let decision = match st.any_hit {
            Some(ah) if !st.opaque => match run_any_hit(&inv_t, st, ah, hit, st.depth + 2) {
                AnyHit::Accept => commit(st, hit),
                AnyHit::Ignore => return 0,
                AnyHit::AcceptAndEnd => {
                    commit(st, hit);
                    st.ended = true;
                    Decision::End
                }
                AnyHit::Fault(s) => return s,
            },
            _ => commit(st, hit),
        };
        unsafe { *accepted = 1 };
        if matches!(decision, Decision::End) {
            // The search is over: end the intersection shader too (ReportHit never returns).
            return Fault::EndSearch as u32;
        }
        0
    }))
    .unwrap_or(Fault::Runtime as u32)
}

unsafe extern "C" fn host_ignore_hit(ctx: *mut InvocationCtx) -> u32 {
    // SAFETY: generated code passes its ctx.
    let ctx = unsafe { &*ctx };
    let inv = unsafe { &*(ctx.runtime as *const Inv) };
    match stage_allowed(ctx, inv, Intrinsic::IgnoreHit) {
        Ok(()) => Fault::IgnoreHit as u32,
        Err(s) => s,
    }
}

unsafe extern "C" fn host_accept_hit_and_end_search(ctx: *mut InvocationCtx) -> u32 {
    // SAFETY: generated code passes its ctx.
    let ctx = unsafe { &*ctx };
    let inv = unsafe { &*(ctx.runtime as *const Inv) };
    match stage_allowed(ctx, inv, Intrinsic::AcceptHitAndEndSearch) {
        Ok(()) => Fault::AcceptHitAndEndSearch as u32,
        Err(s) => s,
    }
}

unsafe extern "C" fn host_call_shader(
    ctx: *mut InvocationCtx,
    index: u32,
    param: *mut u8,
    size: u32,
    type_id: u32,
) -> u32 {
    catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: generated code passes its ctx and its parameter struct.
        let ctx = unsafe { &*ctx };
        let inv = unsafe { &*(ctx.runtime as *const Inv) };
        if let Err(s) = stage_allowed(ctx, inv, Intrinsic::CallShader) {
            return s;
        }
        let pipeline = inv.shared.pipeline;
        let Some(slot) = pipeline.callables.get(index as usize) else {
            return inv.fail(format!(
                "callable shader index {index} is outside the callable shader table ({} records)",
                pipeline.callables.len()
            ));
        };
        let Some(entry) = slot.as_ref().map(|r| &r.entry) else {
            return 0;
        };
        if inv.callable_depth >= MAX_CALLABLE_DEPTH {
            return inv.fail(format!(
                "CallShader nested more than {MAX_CALLABLE_DEPTH} deep (the pipeline stack would overflow: device removed)"
            ));
        }
        if let Err(s) = check_payload(inv, entry, Stage::Callable, size, type_id, "CallShader") {
            return s;
        }
        if inv.traced() {
            inv.trace_line(ctx.depth, format!("CallShader({index}) from `{}`: callable `{}`", inv.shader, entry.name));
        }
        // Callables do not count toward the TraceRay recursion depth.
        invoke(inv, entry, Stage::Callable, ctx.depth, inv.ray, inv.hit, std::ptr::null_mut(), param, inv.callable_depth + 1, index)
    }))
    .unwrap_or(Fault::Runtime as u32)
}

#[derive(Default)]
struct TileResult {
    rays: u64,
    invalid_rays: u64,
    invalid_flags: u64,
    failed: u64,
    first_error: Option<(u64, [u32; 3], String, Option<SourceOffset>)>,
    /// (thread linear index, print order, line); trimmed to the limit on merge.
    prints: Vec<(u64, u32, PrintLine)>,
    dropped_prints: u64,
    print_limit: usize,
}

impl TileResult {
    /// Adds one finished thread; `linear` orders threads for picking the error to report.
    fn thread(&mut self, linear: u64, index: [u32; 3], status: u32, mut t: ThreadState) {
        self.dropped_prints += t.dropped_prints;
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
        self.rays += t.rays;
        self.invalid_rays += t.invalid_rays;
        self.invalid_flags += t.invalid_flags;
        if status != 0 || t.error.is_some() {
            self.failed += 1;
            if self.first_error.as_ref().is_none_or(|(l, ..)| linear < *l) {
                let msg = t
                    .error
                    .unwrap_or_else(|| format!("the shader returned fault code {status}"));
                self.first_error = Some((linear, index, msg, t.error_at));
            }
        }
    }

    fn merge(mut self, r: TileResult) -> TileResult {
        self.rays += r.rays;
        self.invalid_rays += r.invalid_rays;
        self.invalid_flags += r.invalid_flags;
        self.failed += r.failed;
        self.prints.extend(r.prints);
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
    fn trim_prints(&mut self) {
        if self.prints.len() > self.print_limit {
            self.prints.sort_by_key(|(l, i, _)| (*l, *i));
            self.dropped_prints += (self.prints.len() - self.print_limit) as u64;
            self.prints.truncate(self.print_limit);
        }
    }
}

/// Runs the launch shader for one thread: ray generation at `index`, or a compute thread whose
/// system values are `ids` (passed in the payload pointer).
fn run_thread<'a>(
    shared: &'a Shared<'a>,
    index: [u32; 3],
    ids: Option<&mut ComputeIds>,
    groupshared: *mut u8,
    group: Option<&GroupLink<'a>>,
) -> (u32, ThreadState) {
    let thread = RefCell::new(ThreadState::default());
    let inv = Inv {
        group: group.map_or(std::ptr::null(), |g| g as *const GroupLink),
        shared,
        thread: &thread,
        index,
        ray: None,
        hit: None,
        tlas: None,
        trace: std::ptr::null_mut(),
        shader: &shared.pipeline.raygen.name,
        callable_depth: 0,
    };
    let mut ctx = InvocationCtx {
        host: &HOST,
        resources: shared.descs,
        runtime: &inv as *const Inv as *mut c_void,
        stage: shared.pipeline.raygen.stage as u32,
        depth: 0,
        statics: std::ptr::null_mut(),
        groupshared,
        loop_limit: inv.shared.loop_limit,
        dispatch_index: [inv.index[0], inv.index[1], inv.index[2], 0],
        dispatch_dims: [
            inv.shared.dims[0],
            inv.shared.dims[1],
            inv.shared.dims[2],
            0,
        ],
    };
    let payload = ids.map_or(std::ptr::null_mut(), |i| i as *mut ComputeIds as *mut u8);
    // SAFETY: the launch entry has the EntryFn ABI; a ray-generation shader takes no payload
    // and a compute shader reads its `ComputeIds` through it.
    let status = unsafe { (shared.pipeline.raygen.func)(&mut ctx, payload, std::ptr::null()) };
    (status, thread.into_inner())
}

fn run_tile(shared: &Shared, x0: u32, y0: u32, z: u32, tile: u32) -> TileResult {
    let mut r = TileResult {
        print_limit: shared.print_limit,
        ..TileResult::default()
    };
    let [w, h, _] = shared.dims;
    for y in y0..(y0 + tile).min(h) {
        for x in x0..(x0 + tile).min(w) {
            if shared.stop.load(std::sync::atomic::Ordering::Relaxed) {
                return r;
            }
            let index = [x, y, z];
            let (status, t) = run_thread(shared, index, None, std::ptr::null_mut(), None);
            let linear = (z as u64 * h as u64 + y as u64) * w as u64 + x as u64;
            r.thread(linear, index, status, t);
        }
    }
    r
}

/// Runs one thread group of a compute dispatch with its own zeroed `groupshared` memory: its
/// threads one after another in `SV_GroupIndex` order, or, when the entry synchronises at
/// barriers, as coroutines that meet at each barrier.
fn run_group(shared: &Shared, group: [u32; 3]) -> TileResult {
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
    if entry.group_sync {
        run_group_synchronised(shared, &mut threads, gs, &mut r, linear);
        return r;
    }
    for ids in &mut threads {
        let d = ids.dispatch_thread_id;
        let (status, ts) = run_thread(shared, d, Some(ids), gs, None);
        r.thread(linear(d), d, status, ts);
    }
    r
}

/// Stack of one compute thread running as a coroutine: shaders keep their locals on it and
/// compute shaders make no TraceRay calls, so it is far smaller than a worker's.
const COROUTINE_STACK: usize = 1 << 20;

thread_local! {
    /// Coroutine stacks kept for the next group run on this worker thread.
    static STACKS: RefCell<Vec<DefaultStack>> = const { RefCell::new(Vec::new()) };
}

/// Runs a group's threads as coroutines: each runs until it reaches a `…WithGroupSync` barrier
/// or returns; when every thread waits, all go on. A group whose threads do not all reach the
/// barrier (one returned while others wait) is stopped with an error, as is a group in which
/// a thread faults: the waiting threads then return at once, and every coroutine is run to its
/// end before this function returns.
fn run_group_synchronised(
    shared: &Shared,
    threads: &mut [ComputeIds],
    gs: *mut u8,
    r: &mut TileResult,
    linear: impl Fn([u32; 3]) -> u64,
) {
    type Thread = Coroutine<(), (), (u32, ThreadState), DefaultStack>;
    let aborted = Cell::new(false);
    // Read while the coroutines hold the threads' ids.
    let group_thread_ids: Vec<[u32; 3]> = threads.iter().map(|t| t.group_thread_id).collect();
    let mut coroutines: Vec<Thread> = Vec::with_capacity(threads.len());
    for ids in threads.iter_mut() {
        let stack = match STACKS.with(|s| s.borrow_mut().pop()) {
            Some(s) => s,
            None => match DefaultStack::new(COROUTINE_STACK) {
                Ok(s) => s,
                Err(e) => {
                    let d = ids.dispatch_thread_id;
                    let t = ThreadState {
                        error: Some(format!("cannot allocate a thread stack for the group: {e}")),
                        ..ThreadState::default()
                    };
                    r.thread(linear(d), d, Fault::Runtime as u32, t);
                    aborted.set(true);
                    break;
                }
            },
        };
        let aborted = &aborted;
        let body = move |y: &Yielder<(), ()>, ()| {
            let link = GroupLink {
                yielder: y,
                aborted,
            };
            let d = ids.dispatch_thread_id;
            run_thread(shared, d, Some(ids), gs, Some(&link))
        };
        // SAFETY: the body borrows `shared`, `ids` and `aborted`, which outlive every
        // coroutine: each is run to completion below and dropped before this function returns.
        coroutines.push(unsafe { Coroutine::with_stack_unchecked(stack, body) });
    }
    let mut results: Vec<Option<(u32, ThreadState)>> =
        (0..coroutines.len()).map(|_| None).collect();
    let mut live: Vec<usize> = (0..coroutines.len()).collect();
    let mut returned: Option<usize> = None;
    let mut diverged: Option<(usize, String)> = None;
    while !live.is_empty() {
        let mut waiting = Vec::new();
        let mut returned_now = false;
        for &i in &live {
            match coroutines[i].resume(()) {
                CoroutineResult::Yield(()) => waiting.push(i),
                CoroutineResult::Return((status, t)) => {
                    if status != 0 && status != Fault::GroupAborted as u32 {
                        aborted.set(true);
                    }
                    returned_now = true;
                    returned.get_or_insert(i);
                    results[i] = Some((status, t));
                }
            }
        }
        if returned_now && !waiting.is_empty() && !aborted.get() {
            // A thread returned while others wait at a barrier it will never reach.
            let (w, gone) = (waiting[0], returned.unwrap_or(0));
            let (wt, gt) = (group_thread_ids[w], group_thread_ids[gone]);
            let msg = format!(
                "thread ({}, {}, {}) of its group waits at a `GroupMemoryBarrierWithGroupSync`-style barrier that thread ({}, {}, {}) never reaches: it has returned; every thread of a group must reach each synchronising barrier", wt[0], wt[1], wt[2], gt[0], gt[1], gt[2]
            );
            aborted.set(true);
            // Reported on the waiting thread (which then returns with GroupAborted).
            diverged = Some((w, msg));
        }
        live = waiting;
    }
    for c in coroutines {
        let stack = c.into_stack();
        STACKS.with(|s| s.borrow_mut().push(stack));
    }
    if let Some((w, msg)) = diverged {
        if let Some((s, t)) = &mut results[w] {
            *s = Fault::Runtime as u32;
            t.error = Some(msg);
        }
    }
    for (ids, res) in threads.iter().zip(results) {
        let d = ids.dispatch_thread_id;
        match res {
            // Stopped because another thread of the group failed: that one is reported.
            Some((s, t)) if s == Fault::GroupAborted as u32 && t.error.is_none() => {
                r.thread(linear(d), d, 0, t)
            }
            Some((s, t)) => r.thread(linear(d), d, s, t),
            None => {}
        }
    }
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
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .stack_size(WORKER_STACK)
        .build()
        .map_err(|e| RuntimeError::Pipeline(format!("cannot start worker threads: {e}")))?;
    let groups = if compute { total } else { 0 };
    if let Some(p) = &opts.progress {
        p.total.store(
            if compute { groups } else { tiles.len() as u64 },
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
        rays: result.rays,
        invalid_rays: result.invalid_rays,
        invalid_flag_rays: result.invalid_flags,
        time: start.elapsed(),
        prints,
    })
}
