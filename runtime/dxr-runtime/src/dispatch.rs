//! `DispatchRays` and the host functions generated code calls.

use crate::{Bindings, Pipeline, RuntimeError};
use dxr_abi::{
    intrinsic_index, ray_flags, EntryPoint, Fault, HostTable, InvocationCtx, ResourceDesc, Stage,
    TraceRayArgs, INTRINSICS,
};
use dxr_scene::{RayInput, TriangleHit};
use rayon::prelude::*;
use std::cell::RefCell;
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
}

impl Default for DispatchOptions {
    fn default() -> Self {
        DispatchOptions {
            threads: None,
            tile: 16,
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
    /// Worker threads used.
    pub threads: usize,
}

/// Worker stacks are big enough for 31 nested TraceRay levels with large payloads.
const WORKER_STACK: usize = 64 << 20;

/// The largest grid DXR allows (width × height × depth).
const MAX_GRID: u64 = 1 << 30;

struct Shared<'a> {
    pipeline: &'a Pipeline,
    bindings: &'a Bindings,
    descs: *const ResourceDesc,
    dims: [u32; 3],
}

// SAFETY: `descs` points at a descriptor array that outlives the dispatch and is only read.
unsafe impl Sync for Shared<'_> {}

/// Per ray-generation thread: the first error and counters.
#[derive(Default)]
struct ThreadState {
    error: Option<String>,
    rays: u64,
    invalid_rays: u64,
    invalid_flags: u64,
}

#[derive(Clone, Copy)]
struct RayState {
    ray: RayInput,
    flags: u32,
}

/// One running shader invocation; `ctx.runtime` points at it.
struct Inv<'a> {
    shared: &'a Shared<'a>,
    thread: &'a RefCell<ThreadState>,
    index: [u32; 3],
    ray: Option<RayState>,
    hit: Option<(TriangleHit, u32)>,
    shader: &'a str,
}

impl Inv<'_> {
    fn fail(&self, msg: String) -> u32 {
        let mut t = self.thread.borrow_mut();
        if t.error.is_none() {
            t.error = Some(msg);
        }
        Fault::Runtime as u32
    }
}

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
};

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

/// `Texture2D.SampleLevel` on level 0 (D3D11 §7.18.7: point picks `floor(u·W)`, linear blends
/// `floor(u·W − 0.5)` and its neighbour by the fraction). Missing components read (0, 0, 0, 1).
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
        let (t, s) = unsafe {
            (
                &*ctx.resources.add(tex as usize),
                &*ctx.resources.add(sampler as usize),
            )
        };
        let out = unsafe { std::slice::from_raw_parts_mut(out, 4) };
        out.copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
        let (w, h) = (t.width as i64, t.height as i64);
        let comps = (t.stride / 4).clamp(1, 4) as usize;
        if w == 0 || h == 0 || t.data.is_null() {
            return 0;
        }
        // SAFETY: the texture holds width × height texels of `comps` words.
        let texels =
            unsafe { std::slice::from_raw_parts(t.data as *const f32, (w * h) as usize * comps) };
        let fetch = |x: i64, y: i64| -> [f32; 4] {
            let mut c = [0.0, 0.0, 0.0, 1.0];
            match (address(s.height, x, w), address(s.depth, y, h)) {
                (Some(x), Some(y)) => {
                    let i = (y * w + x) as usize * comps;
                    c[..comps].copy_from_slice(&texels[i..i + comps]);
                }
                _ => c = [0.0; 4],
            }
            c
        };
        let (fu, fv) = (u * w as f32, v * h as f32);
        if s.width == 0 {
            let c = fetch(fu.floor() as i64, fv.floor() as i64);
            out.copy_from_slice(&c);
        } else {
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
            for i in 0..4 {
                let top = c00[i] + ax * (c10[i] - c00[i]);
                let bottom = c01[i] + ax * (c11[i] - c01[i]);
                out[i] = top + ay * (bottom - top);
            }
        }
        0
    }))
    .unwrap_or(Fault::Runtime as u32)
}

fn stage_of(ctx: &InvocationCtx) -> Stage {
    Stage::from_u32(ctx.stage).unwrap_or(Stage::RayGeneration)
}

/// Checks the intrinsic table for a call from `ctx`'s stage (the runtime half of the stage rules).
fn stage_allowed(ctx: &InvocationCtx, inv: &Inv, idx: u32) -> Result<(), u32> {
    let stage = stage_of(ctx);
    let Some(info) = INTRINSICS.get(idx as usize) else {
        return Err(inv.fail(format!("unknown intrinsic #{idx}")));
    };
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
        if let Err(s) = stage_allowed(ctx, inv, idx) {
            return s;
        }
        let info = &INTRINSICS[idx as usize];
        let words = sysval_words(ctx, inv, info.name);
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

fn sysval_words(ctx: &InvocationCtx, inv: &Inv, name: &str) -> Option<[u32; 12]> {
    let mut w = [0u32; 12];
    let stage = stage_of(ctx);
    let ray = inv.ray;
    let hit = inv.hit;
    let put3 = |w: &mut [u32; 12], v: [u32; 3]| w[..3].copy_from_slice(&v);
    match name {
        "DispatchRaysIndex" => put3(&mut w, inv.index),
        "DispatchRaysDimensions" => put3(&mut w, inv.shared.dims),
        // One identity instance: object space is world space.
        "WorldRayOrigin" | "ObjectRayOrigin" => put3(&mut w, ray?.ray.origin.map(f)),
        "WorldRayDirection" | "ObjectRayDirection" => put3(&mut w, ray?.ray.direction.map(f)),
        "RayTMin" => w[0] = f(ray?.ray.tmin),
        "RayTCurrent" => {
            w[0] = match (stage, hit) {
                (Stage::Miss, _) | (_, None) => f(ray?.ray.tmax),
                (_, Some((h, _))) => f(h.t),
            }
        }
        "RayFlags" => w[0] = ray?.flags,
        "InstanceIndex" | "InstanceID" | "GeometryIndex" => w[0] = 0,
        "PrimitiveIndex" => w[0] = hit?.0.primitive,
        "HitKind" => w[0] = hit?.1,
        "ObjectToWorld3x4" | "WorldToObject3x4" | "ObjectToWorld" | "WorldToObject" => {
            for (i, v) in [1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0.]
                .iter()
                .enumerate()
            {
                w[i] = f(*v);
            }
        }
        "ObjectToWorld4x3" | "WorldToObject4x3" => {
            for (i, v) in [1., 0., 0., 0., 1., 0., 0., 0., 1., 0., 0., 0.]
                .iter()
                .enumerate()
            {
                w[i] = f(*v);
            }
        }
        _ => return None,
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
        let trace_idx = intrinsic_index("TraceRay").unwrap_or(0);
        if let Err(s) = stage_allowed(ctx, inv, trace_idx) {
            return s;
        }
        trace_ray(ctx, inv, args, payload)
    }))
    .unwrap_or(Fault::Runtime as u32)
}

fn trace_ray(ctx: &InvocationCtx, inv: &Inv, args: &TraceRayArgs, payload: *mut u8) -> u32 {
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
    {
        let mut t = inv.thread.borrow_mut();
        t.rays += 1;
        if ray_flags::invalid_combination(args.ray_flags).is_some() {
            t.invalid_flags += 1;
        }
    }
    let hit = if ray.is_valid() {
        match shared.bindings.accel(args.accel_slot) {
            Some(a) => a.blas.closest_hit(&ray),
            // A null acceleration structure: a guaranteed miss.
            None => None,
        }
    } else {
        // [policy] NaN components or an invalid extent: a miss-only ray, counted for a warning.
        inv.thread.borrow_mut().invalid_rays += 1;
        None
    };
    let state = RayState {
        ray,
        flags: args.ray_flags,
    };
    let (entry, stage, hit_info): (Option<&EntryPoint>, Stage, Option<(TriangleHit, u32)>) =
        match hit {
            Some(h) => {
                if args.ray_flags & ray_flags::SKIP_CLOSEST_HIT_SHADER != 0 {
                    return 0;
                }
                // RayContribution + Multiplier × GeometryIndex + InstanceContribution (fact sheet §4),
                // with one geometry (index 0) in one instance (contribution 0).
                let index = (args.ray_contribution & 0xF) as usize;
                let Some(group) = pipeline.hit_groups.get(index) else {
                    return inv.fail(format!(
                        "hit group index {index} is outside the hit group table ({} records)",
                        pipeline.hit_groups.len()
                    ));
                };
                let kind = if h.front_face {
                    dxr_abi::hit_kind::TRIANGLE_FRONT_FACE
                } else {
                    dxr_abi::hit_kind::TRIANGLE_BACK_FACE
                };
                (group.as_ref(), Stage::ClosestHit, Some((h, kind)))
            }
            None => {
                let index = (args.miss_index & 0xFFFF) as usize;
                let Some(miss) = pipeline.miss.get(index) else {
                    return inv.fail(format!(
                        "miss shader index {index} is outside the miss shader table ({} records)",
                        pipeline.miss.len()
                    ));
                };
                (miss.as_ref(), Stage::Miss, None)
            }
        };
    let Some(entry) = entry else {
        return 0; // a null record: no shader runs
    };
    if let Some(p) = &entry.payload {
        if p.type_id != args.payload_type || p.size != args.payload_size {
            return inv.fail(format!(
                "TraceRay passes a {}-byte payload, but {stage} shader `{}` takes `{}` ({} bytes): payload types must match",
                args.payload_size, entry.name, p.name, p.size
            ));
        }
    }
    let attrs: [f32; 8] = match hit_info {
        Some((h, _)) => [h.barycentrics[0], h.barycentrics[1], 0., 0., 0., 0., 0., 0.],
        None => [0.0; 8],
    };
    let child = Inv {
        shared,
        thread: inv.thread,
        index: inv.index,
        ray: Some(state),
        hit: hit_info,
        shader: &entry.name,
    };
    let mut cctx = InvocationCtx {
        host: &HOST,
        resources: ctx.resources,
        runtime: &child as *const Inv as *mut c_void,
        stage: stage as u32,
        depth: ctx.depth + 1,
        statics: std::ptr::null_mut(),
    };
    // SAFETY: `entry.func` has the EntryFn ABI; payload and attributes outlive the call.
    unsafe { (entry.func)(&mut cctx, payload, attrs.as_ptr() as *const u8) }
}

struct TileResult {
    rays: u64,
    invalid_rays: u64,
    invalid_flags: u64,
    failed: u64,
    first_error: Option<(u64, [u32; 3], String)>,
}

fn run_tile(shared: &Shared, x0: u32, y0: u32, z: u32, tile: u32) -> TileResult {
    let mut r = TileResult {
        rays: 0,
        invalid_rays: 0,
        invalid_flags: 0,
        failed: 0,
        first_error: None,
    };
    let [w, h, _] = shared.dims;
    for y in y0..(y0 + tile).min(h) {
        for x in x0..(x0 + tile).min(w) {
            let thread = RefCell::new(ThreadState::default());
            let index = [x, y, z];
            let inv = Inv {
                shared,
                thread: &thread,
                index,
                ray: None,
                hit: None,
                shader: &shared.pipeline.raygen.name,
            };
            let mut ctx = InvocationCtx {
                host: &HOST,
                resources: shared.descs,
                runtime: &inv as *const Inv as *mut c_void,
                stage: Stage::RayGeneration as u32,
                depth: 0,
                statics: std::ptr::null_mut(),
            };
            // SAFETY: the ray-generation entry has the EntryFn ABI and takes no payload.
            let status = unsafe {
                (shared.pipeline.raygen.func)(&mut ctx, std::ptr::null_mut(), std::ptr::null())
            };
            let t = thread.into_inner();
            r.rays += t.rays;
            r.invalid_rays += t.invalid_rays;
            r.invalid_flags += t.invalid_flags;
            if status != 0 || t.error.is_some() {
                r.failed += 1;
                let linear = (z as u64 * h as u64 + y as u64) * w as u64 + x as u64;
                if r.first_error.as_ref().is_none_or(|(l, _, _)| linear < *l) {
                    let msg = t
                        .error
                        .unwrap_or_else(|| format!("the shader returned fault code {status}"));
                    r.first_error = Some((linear, index, msg));
                }
            }
        }
    }
    r
}

/// Runs the pipeline's ray-generation shader once per grid point, in parallel over tiles.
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
    if total > MAX_GRID {
        return Err(RuntimeError::Pipeline(format!(
            "the dispatch grid {}×{}×{} has {total} threads; DXR allows at most 2^30",
            dims[0], dims[1], dims[2]
        )));
    }
    let descs = bindings.descriptors()?;
    let shared = Shared {
        pipeline,
        bindings,
        descs: descs.as_ptr(),
        dims,
    };
    let tile = opts.tile.max(1);
    let mut tiles = Vec::new();
    for z in 0..dims[2] {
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
    let results: Vec<TileResult> = pool.install(|| {
        tiles
            .par_iter()
            .map(|&(x, y, z)| run_tile(&shared, x, y, z, tile))
            .collect()
    });
    drop(descs);
    let mut stats = DispatchStats {
        threads,
        ..Default::default()
    };
    let mut failed = 0;
    let mut first: Option<(u64, [u32; 3], String)> = None;
    for r in results {
        stats.rays += r.rays;
        stats.invalid_rays += r.invalid_rays;
        stats.invalid_flag_rays += r.invalid_flags;
        failed += r.failed;
        if let Some(e) = r.first_error {
            if first.as_ref().is_none_or(|f| e.0 < f.0) {
                first = Some(e);
            }
        }
    }
    stats.time = start.elapsed();
    if let Some((_, pixel, message)) = first {
        return Err(RuntimeError::Shader {
            message,
            pixel,
            failed_threads: failed,
        });
    }
    Ok(stats)
}
