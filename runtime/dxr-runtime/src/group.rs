//! Compute thread groups that synchronise at barriers: their threads run as coroutines.

use crate::dispatch::{run_thread, Shared, ThreadState, TileResult};
use corosensei::stack::DefaultStack;
use corosensei::{Coroutine, CoroutineResult, Yielder};
use dxr_abi::{ComputeIds, Fault};
use std::cell::{Cell, RefCell};

/// A compute thread's part in its group's synchronisation (see [`run_group_synchronised`]).
pub(crate) struct GroupLink<'a> {
    /// Suspends the thread until every other thread of the group has reached a barrier too.
    pub(crate) yielder: &'a Yielder<(), ()>,
    /// Set when the group is being stopped: a waiting thread then returns at once.
    pub(crate) aborted: &'a Cell<bool>,
}

/// Stack of one compute thread running as a coroutine: shaders keep their locals on it and
/// compute shaders make no TraceRay calls, so it is far smaller than a worker's.
pub(crate) const COROUTINE_STACK: usize = 1 << 20;

thread_local! {
    /// Coroutine stacks kept for the next group run on this worker thread.
    static STACKS: RefCell<Vec<DefaultStack>> = const { RefCell::new(Vec::new()) };
}

/// Runs a group's threads as coroutines: each runs until it reaches a `…WithGroupSync` barrier
/// or returns; when every thread waits, all go on. A group whose threads do not all reach the
/// barrier (one returned while others wait) is stopped with an error, as is a group in which
/// a thread faults: the waiting threads then return at once, and every coroutine is run to its
/// end before this function returns.
pub(crate) fn run_group_synchronised(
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
