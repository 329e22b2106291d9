//! The host table and what every host function shares: the running invocation ([`Inv`]),
//! the panic guard and the stage check; the small host functions live here too.

use crate::dispatch::{Shared, ThreadState};
use crate::group::GroupLink;
use crate::sampling::{host_gather, host_sample, host_sample_layers};
use crate::sysval::host_sysval;
use crate::trace::{host_call_shader, host_report_hit, host_trace_ray};
use crate::trace::{HitInfo, RayState, TraceState};
use crate::SourceOffset;
use dxr_abi::{Fault, HostTable, Intrinsic, InvocationCtx, Stage};
use dxr_scene::Tlas;
use std::cell::RefCell;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// One running shader invocation; `ctx.runtime` points at it.
pub(crate) struct Inv<'a> {
    pub(crate) shared: &'a Shared<'a>,
    pub(crate) thread: &'a RefCell<ThreadState>,
    pub(crate) index: [u32; 3],
    pub(crate) ray: Option<RayState>,
    pub(crate) hit: Option<HitInfo>,
    pub(crate) tlas: Option<&'a Tlas>,
    /// Set while an intersection shader runs.
    pub(crate) trace: *mut TraceState<'a>,
    pub(crate) shader: &'a str,
    pub(crate) callable_depth: u32,
    /// For a compute thread that runs as a coroutine of its group: how it meets the others at
    /// synchronising barriers (null otherwise).
    pub(crate) group: *const GroupLink<'a>,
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

    pub(crate) fn fail(&self, msg: String) -> u32 {
        let mut t = self.thread.borrow_mut();
        if t.error.is_none() {
            t.error = Some(msg);
        }
        Fault::Runtime as u32
    }
}

pub(crate) extern "C" fn host_math1(op: u32, x: f32) -> f32 {
    dxr_abi::MathOp::eval1(op, x)
}

pub(crate) extern "C" fn host_math2(op: u32, x: f32, y: f32) -> f32 {
    dxr_abi::MathOp::eval2(op, x, y)
}

pub(crate) static HOST: HostTable = HostTable {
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

pub(crate) unsafe extern "C" fn host_counter_add(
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

pub(crate) unsafe extern "C" fn host_loop_limit(
    ctx: *mut InvocationCtx,
    file: u32,
    offset: u32,
) -> u32 {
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

pub(crate) unsafe extern "C" fn host_printf(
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

pub(crate) unsafe extern "C" fn host_barrier(ctx: *mut InvocationCtx, mode: u32) -> u32 {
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

pub(crate) unsafe extern "C" fn host_ray_query(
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

pub(crate) fn stage_of(ctx: &InvocationCtx) -> Stage {
    Stage::from_u32(ctx.stage).unwrap_or(Stage::RayGeneration)
}

/// Checks the intrinsic table for a call from `ctx`'s stage (the runtime half of the stage rules).
pub(crate) fn stage_allowed(
    ctx: &InvocationCtx,
    inv: &Inv,
    intrinsic: Intrinsic,
) -> Result<(), u32> {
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

pub(crate) unsafe extern "C" fn host_ignore_hit(ctx: *mut InvocationCtx) -> u32 {
    // SAFETY: generated code passes its ctx.
    let ctx = unsafe { &*ctx };
    let inv = unsafe { &*(ctx.runtime as *const Inv) };
    match stage_allowed(ctx, inv, Intrinsic::IgnoreHit) {
        Ok(()) => Fault::IgnoreHit as u32,
        Err(s) => s,
    }
}

pub(crate) unsafe extern "C" fn host_accept_hit_and_end_search(ctx: *mut InvocationCtx) -> u32 {
    // SAFETY: generated code passes its ctx.
    let ctx = unsafe { &*ctx };
    let inv = unsafe { &*(ctx.runtime as *const Inv) };
    match stage_allowed(ctx, inv, Intrinsic::AcceptHitAndEndSearch) {
        Ok(()) => Fault::AcceptHitAndEndSearch as u32,
        Err(s) => s,
    }
}
