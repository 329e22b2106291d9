//! Threads that meet each other: the threads of a compute group that synchronise at barriers,
//! the lanes of a wave that meet at wave intrinsics, the ray-generation threads of a tile
//! that are sorted at `dx::MaybeReorderThread`, and the packet lanes of a tile whose TraceRays
//! are walked together, run as coroutines on one worker.

use crate::dispatch::{run_thread, run_threads_in, Shared, ThreadState, TileResult};
use crate::wave::{Request, WaveExchange};
use corosensei::stack::DefaultStack;
use corosensei::{Coroutine, CoroutineResult, Yielder};
use dxr_abi::{ComputeIds, Fault};
use dxr_scene::{InstanceHit, RayInput, Tlas};
use std::cell::{Cell, RefCell};

/// Why a coroutine thread stopped before returning.
pub(crate) enum Wait {
    /// At a `…WithGroupSync` barrier.
    Barrier,
    /// At a wave intrinsic; its request is in the thread's lane of the [`WaveExchange`].
    Wave,
    /// At `dx::MaybeReorderThread`; its sort key is in the thread's [`GroupLink::reorder`].
    Reorder,
    /// At a TraceRay to be walked with its block's rays; the ray is in its [`PacketSlot`].
    Trace,
    /// A packet lane's thread has returned; the lane waits for its next thread.
    Finished,
}

/// A ray-generation thread's TraceRay waiting to be walked in a packet ([`run_packets`]).
#[derive(Default)]
pub(crate) struct PacketSlot {
    request: Cell<Option<PacketRay>>,
    result: Cell<Option<InstanceHit>>,
    /// How many packet-path TraceRays the lane's thread has made so far.
    round: Cell<usize>,
}

/// A packet lane's part of [`GroupLink`]: its slot, and what packets have gained so far in
/// the tile (shared by its lanes).
#[derive(Clone, Copy)]
pub(crate) struct PacketLane<'a> {
    slot: &'a PacketSlot,
    policy: &'a PacketPolicy,
}

/// Rounds told apart by [`PacketPolicy`]: a thread's first TraceRays, then all later ones.
const ROUNDS: usize = 8;

/// Whether waiting for the block pays, by round (a thread's n-th packet-path TraceRay): the
/// rays of one round usually come from one call site (primary rays, shadow rays, the bounces
/// of a path), so their coherence is alike. A round whose rays were walked, on average, with
/// fewer than [`MIN_MATES`] rays together is traced ray by ray for the rest of the tile: a lane
/// that waits for rays it will not be walked with only pays for its coroutine switches.
#[derive(Default)]
pub(crate) struct PacketPolicy {
    /// Rays of each round walked so far, and the rays they were walked with (themselves
    /// included).
    rays: [Cell<u32>; ROUNDS],
    mates: [Cell<u32>; ROUNDS],
    /// Rays walked in packets of two or more, and rays traced directly by a lane.
    packed: Cell<u32>,
    direct: Cell<u32>,
    /// Rays of each round tested against the instance boxes before waiting
    /// ([`Tlas::enters_no_instance`]), and those of them that entered none.
    boxed: [Cell<u32>; ROUNDS],
    outside: [Cell<u32>; ROUNDS],
}

/// Where round `round`'s counts are kept (rounds from `ROUNDS - 1` on share the last).
fn round_slot(round: usize) -> usize {
    round.min(ROUNDS - 1)
}

/// A round's rays are walked together on average with at least this many rays, or alone.
const MIN_MATES: u32 = 4;
/// Rays of a round seen before it is judged.
const JUDGE_AFTER: u32 = 32;
/// The box test before waiting pays when at least one in this many rays enters no box: it
/// costs about what that share of the rays' coroutine switches does.
const OUTSIDE_SHARE: u32 = 8;

impl PacketPolicy {
    fn pays(&self, round: usize) -> bool {
        let r = round_slot(round);
        let n = self.rays[r].get();
        n < JUDGE_AFTER || self.mates[r].get() >= MIN_MATES * n
    }

    fn count(&self, round: usize, mates: u32) {
        let r = round_slot(round);
        self.rays[r].set(self.rays[r].get() + 1);
        self.mates[r].set(self.mates[r].get() + mates);
        if mates > 1 {
            self.packed.set(self.packed.get() + 1);
        }
    }

    /// Whether testing a round's rays against the instance boxes before they wait pays: once
    /// [`JUDGE_AFTER`] of them were tested, at least one in [`OUTSIDE_SHARE`] must have
    /// entered no box (shadow rays from surfaces inside the boxes always enter one). A ray
    /// not tested waits and misses in its packet's walk, which tests the boxes lane by lane:
    /// the same answer, for two coroutine switches.
    fn box_test_pays(&self, round: usize) -> bool {
        let r = round_slot(round);
        let n = self.boxed[r].get();
        n < JUDGE_AFTER || OUTSIDE_SHARE * self.outside[r].get() >= n
    }

    fn count_box_test(&self, round: usize, outside: bool) {
        let r = round_slot(round);
        self.boxed[r].set(self.boxed[r].get() + 1);
        self.outside[r].set(self.outside[r].get() + outside as u32);
    }

    /// Whether the lanes pay for themselves: once a tile has traced a few blocks, at least half
    /// of its rays must have been walked in packets (in a path tracer only the primary rays
    /// are, and the lanes' switches cost more than they gain).
    fn lanes_pay(&self) -> bool {
        let total = self.direct.get() + self.rays.iter().map(Cell::get).sum::<u32>();
        total < 2 * JUDGE_AFTER || 2 * self.packed.get() >= total
    }
}

#[derive(Clone, Copy)]
struct PacketRay {
    tlas: *const Tlas,
    ray: RayInput,
    mask: u32,
    round: usize,
    /// The first hit ends the search (an occlusion ray).
    first: bool,
}

/// Traces `ray` (an opaque-path ray: the nearest hit, or with `first` the first one found)
/// with the other rays of the thread's block: suspends the thread until [`run_packets`] has
/// walked them. `None` when this round of rays has not paid for waiting ([`PacketPolicy`]):
/// the caller walks the ray itself.
pub(crate) fn trace_in_packet(
    link: &GroupLink,
    lane: PacketLane,
    tlas: &Tlas,
    ray: RayInput,
    mask: u32,
    first: bool,
) -> Option<Option<InstanceHit>> {
    let PacketLane { slot, policy } = lane;
    let round = slot.round.get();
    slot.round.set(round + 1);
    // A ray that enters no instance's box misses whatever packet it would be walked in (the
    // packet walk tests the box lane by lane, with the same operations): it need not wait for
    // one, nor count for the policy, which judges the rays that are walked.
    if policy.box_test_pays(round) {
        let outside = tlas.enters_no_instance(&ray, mask);
        policy.count_box_test(round, outside);
        if outside {
            return Some(None);
        }
    }
    if !policy.pays(round) {
        policy.direct.set(policy.direct.get() + 1);
        return None;
    }
    slot.request.set(Some(PacketRay {
        tlas,
        ray,
        mask,
        round,
        first,
    }));
    link.yielder.suspend(Wait::Trace);
    Some(slot.result.take())
}

/// A coroutine thread's part in its group's and wave's synchronisation (see [`run_lanes`]).
pub(crate) struct GroupLink<'a> {
    /// Suspends the thread until the others have caught up.
    pub(crate) yielder: &'a Yielder<(), Wait>,
    /// Set when the group is being stopped: a waiting thread then returns at once.
    pub(crate) aborted: &'a Cell<bool>,
    /// The thread's lane and its wave's exchange, when the entry uses wave intrinsics.
    pub(crate) lane: Option<(u32, &'a WaveExchange)>,
    /// The thread's sort key at a reorder point, when the threads reorder.
    pub(crate) reorder: Option<&'a Cell<u128>>,
    /// Where the thread leaves its rays for a packet walk, when its block traces in packets.
    pub(crate) packet: Option<PacketLane<'a>>,
}

/// Stack of one compute thread running as a coroutine: shaders keep their locals on it and
/// compute shaders make no TraceRay calls, so it is far smaller than a worker's.
pub(crate) const COROUTINE_STACK: usize = 1 << 20;

thread_local! {
    /// Coroutine stacks kept for the next group run on this worker thread, by size.
    static STACKS: RefCell<Vec<DefaultStack>> = const { RefCell::new(Vec::new()) };
    static BIG_STACKS: RefCell<Vec<DefaultStack>> = const { RefCell::new(Vec::new()) };
}

/// One thread to run as a coroutine: its dispatch index, and its ids for a compute thread.
pub(crate) struct LaneThread {
    pub(crate) index: [u32; 3],
    pub(crate) ids: Option<ComputeIds>,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum State {
    Runnable,
    AtBarrier,
    AtWave,
    AtReorder,
    Done,
}

/// Runs threads as coroutines on this worker. Each runs until it reaches a `…WithGroupSync`
/// barrier, a wave intrinsic, or returns. Then, in each wave (`wave_size` consecutive
/// threads; `None`: no wave intrinsics), the waiting lanes with the smallest call path and
/// site (source order: the lanes behind the others go first, so lanes that diverged meet
/// again) run their intrinsic together, with exactly those lanes active; when no lane waits at
/// a wave intrinsic and every thread waits at a barrier, all go on. A group whose threads do
/// not all reach the barrier (one returned while others wait) is stopped with an error, as is
/// a group in which a thread faults: the waiting threads then return at once, and every
/// coroutine is run to its end before this function returns.
///
/// With `reorder`, a thread that reaches `dx::MaybeReorderThread` waits there; once every
/// thread that has not returned waits there, they go on one after another in the order of
/// their sort keys (ties in their order before), and the threads keep that order from then
/// on: the threads that continue into the same shader run back to back.
#[allow(clippy::too_many_arguments)]
pub(crate) fn run_lanes(
    shared: &Shared,
    threads: &mut [LaneThread],
    wave_size: Option<u32>,
    big_stacks: bool,
    reorder: bool,
    gs: *mut u8,
    r: &mut TileResult,
    linear: impl Fn([u32; 3]) -> u64,
) {
    type Thread = Coroutine<(), Wait, (u32, ThreadState), DefaultStack>;
    let (cache, stack_size) = if big_stacks {
        (&BIG_STACKS, crate::dispatch::WORKER_STACK)
    } else {
        (&STACKS, COROUTINE_STACK)
    };
    let aborted = Cell::new(false);
    let w = wave_size.unwrap_or(u32::MAX).max(1) as usize;
    let waves: Vec<WaveExchange> = match wave_size {
        Some(size) => (0..threads.len().div_ceil(w))
            .map(|i| WaveExchange::new(size, (threads.len() - i * w).min(w)))
            .collect(),
        None => Vec::new(),
    };
    // Read while the coroutines hold the threads.
    let group_thread_ids: Vec<[u32; 3]> = threads
        .iter()
        .map(|t| t.ids.map_or(t.index, |i| i.group_thread_id))
        .collect();
    let indices: Vec<[u32; 3]> = threads.iter().map(|t| t.index).collect();
    let keys: Vec<Cell<u128>> = (0..if reorder { threads.len() } else { 0 })
        .map(|_| Cell::new(0))
        .collect();
    let mut coroutines: Vec<Thread> = Vec::with_capacity(threads.len());
    for (n, t) in threads.iter_mut().enumerate() {
        let stack = match cache.with(|s| s.borrow_mut().pop()) {
            Some(s) => s,
            None => match DefaultStack::new(stack_size) {
                Ok(s) => s,
                Err(e) => {
                    let st = ThreadState {
                        error: Some(format!("cannot allocate a thread stack: {e}")),
                        ..ThreadState::default()
                    };
                    r.thread(linear(t.index), t.index, Fault::Runtime as u32, st);
                    aborted.set(true);
                    break;
                }
            },
        };
        let aborted = &aborted;
        let lane = waves.get(n / w).map(|x| ((n % w) as u32, x));
        let key = keys.get(n);
        let body = move |y: &Yielder<(), Wait>, ()| {
            let link = GroupLink {
                yielder: y,
                aborted,
                lane,
                reorder: key,
                packet: None,
            };
            run_thread(shared, t.index, t.ids.as_mut(), gs, Some(&link))
        };
        // SAFETY: the body borrows `shared`, `t`, `waves`, `keys` and `aborted`, which outlive every
        // coroutine: each is run to completion below and dropped before this function returns.
        coroutines.push(unsafe { Coroutine::with_stack_unchecked(stack, body) });
    }
    let count = coroutines.len();
    let mut results: Vec<Option<(u32, ThreadState)>> = (0..count).map(|_| None).collect();
    let mut state = vec![State::Runnable; count];
    let mut diverged: Option<(usize, String)> = None;
    // The order threads are resumed in: launch order until a reorder point sorts it.
    let mut order: Vec<usize> = (0..count).collect();
    loop {
        for &i in &order {
            if state[i] != State::Runnable {
                continue;
            }
            state[i] = match coroutines[i].resume(()) {
                CoroutineResult::Yield(Wait::Barrier) => State::AtBarrier,
                CoroutineResult::Yield(Wait::Wave) => State::AtWave,
                CoroutineResult::Yield(Wait::Reorder) => State::AtReorder,
                // Only the lanes of `run_packets` trace in packets.
                CoroutineResult::Yield(Wait::Trace | Wait::Finished) => State::Runnable,
                CoroutineResult::Return((status, t)) => {
                    if status != 0 && status != Fault::GroupAborted as u32 {
                        aborted.set(true);
                    }
                    results[i] = Some((status, t));
                    State::Done
                }
            };
        }
        if aborted.get() {
            // Waiting threads see `aborted` and return.
            let mut any = false;
            for s in state
                .iter_mut()
                .filter(|s| matches!(s, State::AtBarrier | State::AtWave | State::AtReorder))
            {
                *s = State::Runnable;
                any = true;
            }
            if any {
                continue;
            }
            break;
        }
        let mut progressed = false;
        for (wi, wave) in waves.iter().enumerate() {
            let first = wi * w;
            let lanes = first..(first + w).min(count);
            let mut behind: Option<usize> = None;
            for i in lanes.clone().filter(|i| state[*i] == State::AtWave) {
                if behind.is_none_or(|b| wave.cmp_keys(i - first, b - first).is_lt()) {
                    behind = Some(i);
                }
            }
            let Some(behind) = behind else { continue };
            let active: Vec<usize> = lanes
                .filter(|i| {
                    state[*i] == State::AtWave && wave.cmp_keys(*i - first, behind - first).is_eq()
                })
                .collect();
            let members: Vec<u32> = active.iter().map(|i| (i - first) as u32).collect();
            wave.execute(&members);
            for i in active {
                state[i] = State::Runnable;
            }
            progressed = true;
        }
        if progressed {
            continue;
        }
        // Every thread still running waits at a reorder point: sort them by key (stable, so
        // equal keys keep their order) and let them go on in that order.
        if state.contains(&State::AtReorder)
            && state
                .iter()
                .all(|s| matches!(s, State::AtReorder | State::Done))
        {
            order.sort_by_key(|&i| (state[i] != State::AtReorder, keys[i].get()));
            for s in state.iter_mut().filter(|s| **s == State::AtReorder) {
                *s = State::Runnable;
            }
            continue;
        }
        let waiting: Vec<usize> = (0..count)
            .filter(|i| state[*i] == State::AtBarrier)
            .collect();
        let Some(&first_waiting) = waiting.first() else {
            break;
        };
        if let Some(gone) = (0..count).find(|i| state[*i] == State::Done) {
            // A thread returned while others wait at a barrier it will never reach.
            let (wt, gt) = (group_thread_ids[first_waiting], group_thread_ids[gone]);
            let msg = format!(
                "thread ({}, {}, {}) of its group waits at a `GroupMemoryBarrierWithGroupSync`-style barrier that thread ({}, {}, {}) never reaches: it has returned; every thread of a group must reach each synchronising barrier", wt[0], wt[1], wt[2], gt[0], gt[1], gt[2]
            );
            aborted.set(true);
            // Reported on the waiting thread (which then returns with GroupAborted).
            diverged = Some((first_waiting, msg));
        }
        for i in waiting {
            state[i] = State::Runnable;
        }
    }
    for c in coroutines {
        let stack = c.into_stack();
        cache.with(|s| s.borrow_mut().push(stack));
    }
    if let Some((w, msg)) = diverged {
        if let Some((s, t)) = &mut results[w] {
            *s = Fault::Runtime as u32;
            t.error = Some(msg);
        }
    }
    for (d, res) in indices.into_iter().zip(results) {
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

/// Suspends a ray-generation thread at `dx::MaybeReorderThread` with its sort key, until the
/// threads of its tile go on sorted.
pub(crate) fn wait_at_reorder(link: &GroupLink, key: u128) {
    if let Some(k) = link.reorder {
        k.set(key);
        link.yielder.suspend(Wait::Reorder);
    }
}

/// Suspends a coroutine thread at a wave intrinsic until its wave has run it; the result (or
/// the error) is then in its lane.
pub(crate) fn wait_at_wave(link: &GroupLink, ex: &WaveExchange, lane: u32, req: Request) {
    ex.request(lane, req);
    link.yielder.suspend(Wait::Wave);
}

/// Most threads of a packet block: 4 × 2 pixels, the packet walk's 8 lanes.
pub(crate) const PACKET: usize = 8;

/// A packet lane: a coroutine that runs ray-generation threads one after another.
type Lane = Coroutine<(), Wait, (), DefaultStack>;

/// How many blocks past the oldest unfinished one a lane may start threads of.
const AHEAD: usize = 16;
/// The reach of the lanes grows by at least this many blocks at a time (see [`run_blocks`]);
/// below `AHEAD + 1`, so the oldest block stays within reach.
const REACH_STEP: usize = AHEAD / 2;

/// What the packet lanes of a tile and their scheduler share.
struct LaneShared {
    /// Lanes start threads of the blocks below this.
    reach: Cell<usize>,
    /// The block of each lane's latest thread.
    at: [Cell<usize>; PACKET],
    /// Set when the tile is done: waiting lanes return.
    done: Cell<bool>,
}

/// Runs the ray-generation threads of `blocks` (each at most [`PACKET`] neighbouring pixels)
/// on this worker as [`PACKET`] coroutine lanes: lane k runs the k-th thread of each block,
/// block after block. A thread runs until it returns or reaches a TraceRay that
/// [`trace_in_packet`] takes; the rays of the oldest block not yet done are walked together,
/// by structure and mask ([`Tlas::nearest_triangles_packet`]: the hits each ray's own walk
/// finds), and those threads go on, each into its closest-hit or miss shader. A thread that
/// faults stops alone, as it would one after another.
///
/// A lane goes straight on from one thread to its next, up to [`AHEAD`] blocks past the
/// oldest, and waits only at a packet TraceRay, whose ray waits until its block is the oldest:
/// the packets are those of running the blocks one after another, and a thread costs two
/// coroutine switches per packet-path TraceRay and none otherwise (a thread whose rays the
/// policy traces one by one, or that traces none, runs without switching).
pub(crate) fn run_packets(
    shared: &Shared,
    blocks: &[([[u32; 3]; PACKET], usize)],
    r: &mut TileResult,
    linear: impl Fn([u32; 3]) -> u64,
) {
    let slots: [PacketSlot; PACKET] = Default::default();
    let policy = PacketPolicy::default();
    let ls = LaneShared {
        reach: Cell::new(0),
        at: Default::default(),
        done: Cell::new(false),
    };
    let states: [RefCell<ThreadState>; PACKET] =
        std::array::from_fn(|_| RefCell::new(ThreadState::new(shared)));
    let aborted = Cell::new(false);
    // Lanes hand in their threads' results themselves, between two threads.
    let result = RefCell::new(r);
    let linear = &linear;
    // A returned thread's result into the tile's; its state reset for the next thread.
    let hand_in = |state: &RefCell<ThreadState>, index: [u32; 3], status: u32| {
        let mut t = state.borrow_mut();
        result
            .borrow_mut()
            .thread_keeping_counts(linear(index), index, status, &mut t);
        t.reset(shared);
    };
    let mut lanes: Vec<Lane> = Vec::with_capacity(PACKET);
    for n in 0..PACKET {
        let stack = match BIG_STACKS.with(|s| s.borrow_mut().pop()) {
            Some(s) => s,
            None => match DefaultStack::new(crate::dispatch::WORKER_STACK) {
                Ok(s) => s,
                Err(e) => {
                    // Without its lanes the tile's threads cannot run: each reports why.
                    let mut r = result.borrow_mut();
                    for (block, len) in blocks {
                        for &index in &block[..*len] {
                            let st = ThreadState {
                                error: Some(format!("cannot allocate a thread stack: {e}")),
                                ..ThreadState::default()
                            };
                            r.thread(linear(index), index, Fault::Runtime as u32, st);
                        }
                    }
                    break;
                }
            },
        };
        let (slot, state, aborted, ls) = (&slots[n], &states[n], &aborted, &ls);
        let lane = PacketLane {
            slot,
            policy: &policy,
        };
        let body = move |y: &Yielder<(), Wait>, ()| {
            let link = GroupLink {
                yielder: y,
                aborted,
                lane: None,
                reorder: None,
                packet: Some(lane),
            };
            // The next block to look for this lane's thread in.
            let mut b = 0;
            let next = || loop {
                while b < ls.reach.get() && blocks[b].1 <= n {
                    b += 1;
                }
                if b < ls.reach.get() {
                    ls.at[n].set(b);
                    slot.round.set(0);
                    b += 1;
                    return Some(blocks[b - 1].0[n]);
                }
                if ls.done.get() {
                    return None;
                }
                y.suspend(Wait::Finished);
            };
            let done = |index, status| hand_in(state, index, status);
            let none = std::ptr::null_mut();
            run_threads_in(shared, none, Some(&link), state, none, next, done);
        };
        // SAFETY: the body borrows `shared`, `blocks`, `slots`, `policy`, `ls`, `states`,
        // `aborted` and, through `hand_in`, `result` and `linear`, which outlive every lane: each is run to its end
        // below and dropped before this function returns.
        lanes.push(unsafe { Coroutine::with_stack_unchecked(stack, body) });
    }
    if lanes.len() == PACKET {
        let through = run_blocks(shared, blocks, &mut lanes, &slots, &ls, &policy, &result);
        // The rest of the tile one thread after another, on this worker's stack.
        let mut rest = blocks[through..]
            .iter()
            .take_while(|_| !shared.stop.load(std::sync::atomic::Ordering::Relaxed))
            .flat_map(|(block, len)| block[..*len].iter().copied());
        let none = std::ptr::null_mut();
        let done = |index, status| hand_in(&states[0], index, status);
        run_threads_in(shared, none, None, &states[0], none, || rest.next(), done);
    }
    // Every lane returns and gives its stack back.
    ls.done.set(true);
    for mut lane in lanes {
        if !lane.done() {
            let _ = lane.resume(());
        }
        let stack = lane.into_stack();
        BIG_STACKS.with(|s| s.borrow_mut().push(stack));
    }
    // The lanes' counts, summed over the threads each ran.
    let r = result.into_inner();
    for t in &states {
        r.counts.add(&t.borrow().counts);
    }
}

/// Runs `blocks` on the lanes, walking the oldest block's waiting rays in packets, until the
/// lanes stop paying for themselves ([`PacketPolicy::lanes_pay`]) or the dispatch stops;
/// returns how many blocks they ran (each lane then waits for more blocks).
fn run_blocks(
    shared: &Shared,
    blocks: &[([[u32; 3]; PACKET], usize)],
    lanes: &mut [Lane],
    slots: &[PacketSlot; PACKET],
    ls: &LaneShared,
    policy: &PacketPolicy,
    r: &RefCell<&mut TileResult>,
) -> usize {
    // Per lane: whether it can go on (new blocks to start threads of, or its walked ray's
    // hit), and whether it waits at a packet TraceRay (its ray in its slot, its thread in
    // block `ls.at`).
    let mut ready = [true; PACKET];
    let mut parked = [false; PACKET];
    // The oldest block with a thread still to return, and the end of the blocks the lanes run.
    let mut oldest = 0;
    let mut end = blocks.len();
    ls.reach.set(end.min(AHEAD + 1));
    loop {
        // Resume the lanes that can go on; each stops at a packet TraceRay or once it has no
        // more threads to start.
        for n in 0..PACKET {
            if !ready[n] {
                continue;
            }
            ready[n] = false;
            match lanes[n].resume(()) {
                CoroutineResult::Yield(Wait::Trace) => parked[n] = true,
                // The lane waits for more blocks, or it ended, which only `done` makes it.
                CoroutineResult::Yield(Wait::Finished) | CoroutineResult::Return(()) => {}
                // No other wait reaches a packet lane (barriers, waves and reorder points have
                // their own schedulers); if one did, the thread simply goes on.
                CoroutineResult::Yield(_) => ready[n] = true,
            }
        }
        // The oldest block's waiting rays, by structure and mask in lane order (in practice
        // one packet).
        let mut walked_any = false;
        let waits = |i: usize, parked: &[bool; PACKET]| parked[i] && ls.at[i].get() == oldest;
        while let Some(first) = (0..PACKET).find(|&i| waits(i, &parked)) {
            walked_any = true;
            parked[first] = false;
            ready[first] = true;
            let Some(key) = slots[first].request.take() else {
                continue;
            };
            let mut ids = [first; PACKET];
            let mut rays = [key.ray; PACKET];
            let mut rounds = [key.round; PACKET];
            let mut n = 1;
            for i in first + 1..PACKET {
                match slots[i].request.get() {
                    Some(q)
                        if waits(i, &parked)
                            && q.tlas == key.tlas
                            && q.mask == key.mask
                            && q.first == key.first =>
                    {
                        ids[n] = i;
                        rays[n] = q.ray;
                        rounds[n] = q.round;
                        n += 1;
                        parked[i] = false;
                        ready[i] = true;
                        slots[i].request.set(None);
                    }
                    _ => {}
                }
            }
            let mut out = [None; PACKET];
            // SAFETY: the structure is bound for the whole dispatch; the threads that asked
            // are suspended in their TraceRay.
            let tlas = unsafe { &*key.tlas };
            let walked = tlas.nearest_triangles_packet(&rays[..n], key.mask, key.first, &mut out);
            r.borrow_mut().packet_rays += walked as u64;
            // Rays walked together count their packet's size; the others, themselves. Rays
            // that entered no structure's box cost nothing either way and are not counted.
            let mates = if walked > 1 { walked as u32 } else { 1 };
            for (j, &i) in ids[..n].iter().enumerate() {
                slots[i].result.set(out[j]);
                if walked > 0 {
                    policy.count(rounds[j], mates);
                }
            }
        }
        if walked_any || ready.contains(&true) {
            continue;
        }
        // No thread of the oldest block waits (each has returned; the lanes wait at rays of
        // later blocks, or for blocks): the next block is the oldest.
        oldest += 1;
        if oldest >= end {
            return end;
        }
        if shared.stop.load(std::sync::atomic::Ordering::Relaxed) || !policy.lanes_pay() {
            // The blocks the lanes may have started finish on them; the caller runs the rest.
            end = end.min(ls.reach.get());
        }
        // Raised in steps of `REACH_STEP` blocks (or to the end): a lane waiting for blocks
        // then starts several threads per resume instead of one, and each resume is two
        // coroutine switches (on a frame where most rays miss everything, most lanes run ahead
        // and wait so: in the kitchen's 1024² Lambert frame 490k such waits when the reach rose
        // block by block with 8 blocks ahead, 72k now, against 404k packet waits).
        let reach = end.min(oldest + AHEAD + 1);
        if reach > ls.reach.get() && (reach == end || reach >= ls.reach.get() + REACH_STEP) {
            ls.reach.set(reach);
            // The lanes that wait for blocks go on.
            for n in 0..PACKET {
                ready[n] |= !parked[n];
            }
        }
    }
}
