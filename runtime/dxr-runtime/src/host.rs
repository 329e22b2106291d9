//! The host table and what every host function shares: the running invocation ([`Inv`]),
//! the panic guard and the stage check; the small host functions live here too.

use crate::dispatch::{Shared, ThreadState};
use crate::group::GroupLink;
use crate::sampling::{host_gather, host_sample, host_sample_layers};
use crate::sysval::host_sysval;
use crate::trace::{host_call_shader, host_report_hit, host_trace_ray};
use crate::trace::{HitInfo, RayState, TraceState};
use crate::SourceOffset;
use dxr_abi::{Fault, HostFn, HostTable, Intrinsic, InvocationCtx, Stage};
use dxr_scene::Tlas;
use std::cell::RefCell;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// One running shader invocation; `ctx.runtime` points at it.
pub(crate) struct Inv<'a> {
    pub(crate) shared: &'a Shared<'a>,
    pub(crate) thread: &'a RefCell<ThreadState>,
    pub(crate) index: [u32; 3],
    /// The ray and the hit the invocation sees (null: none), held by the caller of
    /// `trace::invoke` for the whole invocation: by pointer, as copying them into every
    /// invocation's `Inv` cost a fifth of `invoke`.
    pub(crate) ray: *const RayState,
    pub(crate) hit: *const HitInfo,
    pub(crate) tlas: Option<&'a Tlas>,
    /// Set while an intersection shader runs.
    pub(crate) trace: *mut TraceState<'a>,
    pub(crate) shader: &'a str,
    pub(crate) callable_depth: u32,
    /// The thread's loop budget (`InvocationCtx::loop_budget`), shared by all its invocations.
    pub(crate) budget: *mut u64,
    /// For a compute thread that runs as a coroutine of its group: how it meets the others at
    /// synchronising barriers (null otherwise).
    pub(crate) group: *const GroupLink<'a>,
}

impl Inv<'_> {
    pub(crate) fn ray(&self) -> Option<&RayState> {
        // SAFETY: null or the caller's ray, alive while the invocation runs (see `ray`).
        unsafe { self.ray.as_ref() }
    }

    pub(crate) fn hit(&self) -> Option<&HitInfo> {
        // SAFETY: null or the caller's hit, alive while the invocation runs (see `hit`).
        unsafe { self.hit.as_ref() }
    }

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
    hit_object: crate::hit_object::host_hit_object,
    sample_layers: host_sample_layers,
    barrier: host_barrier,
    printf: host_printf,
    loop_limit: host_loop_limit,
    gather: host_gather,
    sample_cmp: crate::sampling::host_sample_cmp,
    gather_cmp: crate::sampling::host_gather_cmp,
    counter_add: host_counter_add,
    wave: crate::wave::host_wave,
    wave_call: crate::wave::host_wave_call,
};

/// Defines host functions. Each unpacks the context, catches panics (a panic must not unwind
/// into JIT code; it becomes the invocation's error, see [`guard`]), checks the stage table
/// when a row is named, then runs its body with `ctx: &InvocationCtx` and `inv: &Inv`; the
/// body returns the status.
macro_rules! host_fns {
    ($(
        $(#[doc = $doc:literal])*
        fn $name:ident($ctx:ident, $inv:ident $(, $arg:ident: $ty:ty)* $(,)?)
            for $hf:ident $(if $row:ident)? $body:block
    )*) => {
        $(
            $(#[doc = $doc])*
            pub(crate) unsafe extern "C" fn $name(
                ctx: *mut dxr_abi::InvocationCtx
                $(, $arg: $ty)*
            ) -> u32 {
                $crate::host::guard(ctx, dxr_abi::HostFn::$hf, |$ctx, $inv| {
                    $(
                        if let Err(s) =
                            $crate::host::stage_allowed($ctx, $inv, dxr_abi::Intrinsic::$row)
                        {
                            return s;
                        }
                    )?
                    $body
                })
            }
        )*
    };
}
pub(crate) use host_fns;

/// The frame of every host function: the running invocation from `ctx`, and a panic turned
/// into a [`RuntimeError`](crate::RuntimeError) of the thread instead of unwinding into JIT
/// code (which would abort the process). Inlined into each host function: one frame fewer
/// between the shader and the body (see `trace::trace_ray`).
#[inline(always)]
pub(crate) fn guard(
    ctx: *mut InvocationCtx,
    f: HostFn,
    body: impl FnOnce(&InvocationCtx, &Inv) -> u32,
) -> u32 {
    // SAFETY: generated code passes the context it was given, whose `runtime` is the `Inv` of
    // the running invocation; both outlive the call.
    let ctx = unsafe { &*ctx };
    let inv = unsafe { &*(ctx.runtime as *const Inv) };
    let run = AssertUnwindSafe(|| {
        if inv.shared.panic_in == Some(f) {
            panic!("a panic injected for testing (DispatchOptions::panic_in)");
        }
        body(ctx, inv)
    });
    match catch_unwind(run) {
        Ok(status) => status,
        Err(payload) => {
            let why = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "no message".into());
            let msg = format!(
                "internal error: the runtime's `{}` host function panicked ({why}) in {} shader `{}`; this is a bug in dxr-run",
                f.name(),
                stage_of(ctx),
                inv.shader
            );
            // The unwinding dropped every borrow the body held; should one remain, the
            // thread still fails, with the status alone.
            if let Ok(mut t) = inv.thread.try_borrow_mut() {
                if t.error.is_none() {
                    t.error = Some(msg);
                }
            }
            Fault::Runtime as u32
        }
    }
}

pub(crate) fn stage_of(ctx: &InvocationCtx) -> Stage {
    Stage::from_u32(ctx.stage).unwrap_or(Stage::RayGeneration)
}

/// Checks the intrinsic table for a call from `ctx`'s stage (the runtime half of the stage rules).
/// Inlined: the check is a table load and a bit test, the call around it cost more (20
/// instructions of every TraceRay); only the failure is a call.
#[inline(always)]
pub(crate) fn stage_allowed(
    ctx: &InvocationCtx,
    inv: &Inv,
    intrinsic: Intrinsic,
) -> Result<(), u32> {
    if intrinsic.info().stages.contains(stage_of(ctx)) {
        return Ok(());
    }
    Err(stage_violation(ctx, inv, intrinsic))
}

#[cold]
#[inline(never)]
fn stage_violation(ctx: &InvocationCtx, inv: &Inv, intrinsic: Intrinsic) -> u32 {
    let stage = stage_of(ctx);
    let info = intrinsic.info();
    inv.fail(format!(
        "`{}` was called from {stage} shader `{}`, where DXR does not allow it",
        info.name, inv.shader
    ));
    Fault::StageViolation as u32
}

host_fns! {
    /// `IncrementCounter`/`DecrementCounter`/`Append`/`Consume`: the hidden counter of a
    /// structured buffer.
    fn host_counter_add(_ctx, inv, slot: u32, delta: u32, old: *mut u32) for CounterAdd {
        // Slot −1 (a resource-array index out of range) has no counter: nothing happens.
        let v = inv.shared.counters.get(slot as usize).map_or(0, |c| {
            c.fetch_add(delta, std::sync::atomic::Ordering::SeqCst)
        });
        // SAFETY: generated code passes a result word.
        unsafe { *old = v };
        0
    }

    /// The loop watchdog fired: stops the thread and skips the threads not yet started.
    fn host_loop_limit(ctx, inv, file: u32, offset: u32) for LoopLimit {
        inv.shared
            .stop
            .store(true, std::sync::atomic::Ordering::Relaxed);
        let mut t = inv.thread.borrow_mut();
        if t.error.is_none() {
            t.error = Some(format!(
                "{} shader `{}`: this dispatch thread ran more than {} loop iterations (over all its loops, calls and shaders): an endless loop? (the limit is --loop-limit; the threads not yet started were skipped)",
                stage_of(ctx),
                inv.shader,
                inv.shared.loop_limit
            ));
            t.error_at = Some(SourceOffset { file, offset });
        }
        Fault::Runtime as u32
    }

    /// `printf`: a line of the thread's log.
    fn host_printf(_ctx, inv, format: *const u8, format_len: u32, args: *const u64, count: u32)
        for Printf if Printf
    {
        if inv.shared.print_filter.is_some_and(|f| f != inv.index) {
            return 0;
        }
        let mut t = inv.thread.borrow_mut();
        if t.prints.len() >= inv.shared.print_limit {
            t.dropped_prints += 1;
            return 0;
        }
        // SAFETY: generated code passes its format string (a data object of the library) and
        // a stack buffer of `count` words.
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
    }

    /// The six barriers (all rows allow the same stages).
    fn host_barrier(_ctx, inv, mode: u32) for Barrier if GroupMemoryBarrierWithGroupSync {
        // A group's threads share one worker thread, so groupshared accesses need no fence;
        // other groups run in parallel on other workers, so buffer and texture accesses do.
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
        link.yielder.suspend(crate::group::Wait::Barrier);
        if link.aborted.get() {
            return Fault::GroupAborted as u32;
        }
        0
    }

    /// Every `RayQuery` method.
    fn host_ray_query(ctx, inv, handle: u32, op: u32, args: *const u32, out: *mut u32)
        for RayQuery if RayQuery
    {
        // SAFETY: generated code passes two 12-word buffers on its stack.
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
    }

    /// `IgnoreHit()` ends the any-hit shader.
    fn host_ignore_hit(_ctx, _inv) for IgnoreHit if IgnoreHit {
        Fault::IgnoreHit as u32
    }

    /// `AcceptHitAndEndSearch()` ends the any-hit shader and the search.
    fn host_accept_hit_and_end_search(_ctx, _inv)
        for AcceptHitAndEndSearch if AcceptHitAndEndSearch
    {
        Fault::AcceptHitAndEndSearch as u32
    }
}
