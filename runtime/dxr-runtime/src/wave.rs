//! Wave and quad intrinsics: what the lanes of a wave exchange when they meet at one (see
//! [`crate::group::run_lanes`] for how they meet), and the host functions.

use crate::group::wait_at_wave;
use crate::host::{host_fns, stage_allowed, stage_of};
use crate::SourceOffset;
use dxr_abi::{ElemScalar, Fault, Intrinsic, IntrinsicKind, WaveKind, WAVE_ARG_WORDS};
use std::cell::RefCell;

/// The operands of one lane at a wave intrinsic.
#[derive(Clone)]
pub(crate) struct Request {
    /// Where the lane is: the sites of the calls that led here, then the intrinsic's (word
    /// pairs, see [`dxr_abi::HostFn::Wave`]). Lanes with equal keys are at the same dynamic
    /// instance of the intrinsic; a smaller key is behind in source and loop order.
    pub(crate) key: Vec<u32>,
    pub(crate) op: Intrinsic,
    pub(crate) kind: WaveKind,
    pub(crate) args: [u32; WAVE_ARG_WORDS],
}

/// Words of a result.
pub(crate) type Words = [u32; 8];

#[derive(Default)]
struct Lane {
    /// Sites of the calls of the functions the lane is in (that reach wave intrinsics).
    path: Vec<Vec<u32>>,
    request: Option<Request>,
    result: Option<Result<Words, String>>,
}

/// The lanes of one wave: what each is waiting with, and what it gets back.
pub(crate) struct WaveExchange {
    /// `WaveGetLaneCount()`.
    pub(crate) size: u32,
    lanes: Vec<RefCell<Lane>>,
}

impl WaveExchange {
    /// A wave of `size` lanes of which the first `threads` have a thread.
    pub(crate) fn new(size: u32, threads: usize) -> WaveExchange {
        WaveExchange {
            size,
            lanes: (0..threads)
                .map(|_| RefCell::new(Lane::default()))
                .collect(),
        }
    }

    /// How two waiting lanes' places compare (call path and site, see [`Request::key`]).
    pub(crate) fn cmp_keys(&self, a: usize, b: usize) -> std::cmp::Ordering {
        let (la, lb) = (self.lanes[a].borrow(), self.lanes[b].borrow());
        fn key(l: &Lane) -> &[u32] {
            l.request.as_ref().map_or(&[], |r| r.key.as_slice())
        }
        key(&la).cmp(key(&lb))
    }

    pub(crate) fn request(&self, lane: u32, mut req: Request) {
        let mut l = self.lanes[lane as usize].borrow_mut();
        let mut key = l.path.concat();
        key.append(&mut req.key);
        req.key = key;
        l.request = Some(req);
    }

    /// Runs the intrinsic the lanes `members` (ascending) wait at, with exactly them active.
    pub(crate) fn execute(&self, members: &[u32]) {
        let reqs: Vec<Request> = members
            .iter()
            .filter_map(|m| self.lanes[*m as usize].borrow_mut().request.take())
            .collect();
        let Some(first) = reqs.first() else { return };
        let (op, kind) = (first.op, first.kind);
        let lanes: Vec<(u32, [u32; WAVE_ARG_WORDS])> = members
            .iter()
            .zip(&reqs)
            .map(|(m, r)| (*m, r.args))
            .collect();
        let out = evaluate(op, kind, self.size, &lanes);
        for (m, res) in members.iter().zip(out) {
            self.lanes[*m as usize].borrow_mut().result = Some(res);
        }
    }

    fn take_result(&self, lane: u32) -> Result<Words, String> {
        self.lanes[lane as usize]
            .borrow_mut()
            .result
            .take()
            .unwrap_or_else(|| Err("a wave intrinsic resumed without a result".into()))
    }
}

/// A scalar of any kind, read from its words.
#[derive(Clone, Copy, Debug)]
enum Num {
    F(f32),
    I(i32),
    U(u32),
    B(bool),
    I64(i64),
    U64(u64),
    D(f64),
}

fn read(k: ElemScalar, w: &[u32], c: usize) -> Num {
    let wide = |i: usize| w[2 * i] as u64 | (w[2 * i + 1] as u64) << 32;
    match k {
        ElemScalar::Float => Num::F(f32::from_bits(w[c])),
        ElemScalar::Int => Num::I(w[c] as i32),
        ElemScalar::Bool => Num::B(w[c] != 0),
        ElemScalar::Int64 => Num::I64(wide(c) as i64),
        ElemScalar::Uint64 => Num::U64(wide(c)),
        ElemScalar::Double => Num::D(f64::from_bits(wide(c))),
        _ => Num::U(w[c]),
    }
}

fn write(v: Num, out: &mut Words, c: usize) {
    let mut wide = |x: u64| {
        out[2 * c] = x as u32;
        out[2 * c + 1] = (x >> 32) as u32;
    };
    match v {
        Num::F(x) => out[c] = x.to_bits(),
        Num::I(x) => out[c] = x as u32,
        Num::U(x) => out[c] = x,
        Num::B(x) => out[c] = x as u32,
        Num::I64(x) => wide(x as u64),
        Num::U64(x) => wide(x),
        Num::D(x) => wide(x.to_bits()),
    }
}

#[derive(Clone, Copy)]
enum Fold {
    Sum,
    Product,
    Min,
    Max,
    And,
    Or,
    Xor,
}

fn fold(f: Fold, a: Num, b: Num) -> Num {
    use Num::*;
    macro_rules! int {
        ($x:expr, $y:expr, $wrap_add:ident, $wrap_mul:ident) => {
            match f {
                Fold::Sum => $x.$wrap_add($y),
                Fold::Product => $x.$wrap_mul($y),
                Fold::Min => $x.min($y),
                Fold::Max => $x.max($y),
                Fold::And => $x & $y,
                Fold::Or => $x | $y,
                Fold::Xor => $x ^ $y,
            }
        };
    }
    macro_rules! float {
        ($x:expr, $y:expr) => {
            match f {
                Fold::Sum => $x + $y,
                Fold::Product => $x * $y,
                // As HLSL `min`/`max`: a NaN operand yields the other.
                Fold::Min => $x.min($y),
                Fold::Max => $x.max($y),
                // Bitwise folds take integers only (checked by the compiler).
                _ => $x,
            }
        };
    }
    match (a, b) {
        (I(x), I(y)) => I(int!(x, y, wrapping_add, wrapping_mul)),
        (U(x), U(y)) => U(int!(x, y, wrapping_add, wrapping_mul)),
        (I64(x), I64(y)) => I64(int!(x, y, wrapping_add, wrapping_mul)),
        (U64(x), U64(y)) => U64(int!(x, y, wrapping_add, wrapping_mul)),
        (F(x), F(y)) => F(float!(x, y)),
        (D(x), D(y)) => D(float!(x, y)),
        (x, _) => x,
    }
}

/// The value `fold` starts from for an exclusive prefix (the sum or product of no lanes).
fn identity(f: Fold, k: ElemScalar) -> Num {
    let one = matches!(f, Fold::Product);
    match k {
        ElemScalar::Float => Num::F(one as u8 as f32),
        ElemScalar::Int => Num::I(one as i32),
        ElemScalar::Int64 => Num::I64(one as i64),
        ElemScalar::Uint64 => Num::U64(one as u64),
        ElemScalar::Double => Num::D(one as u8 as f64),
        ElemScalar::Bool => Num::B(one),
        _ => Num::U(one as u32),
    }
}

fn equal(a: Num, b: Num) -> bool {
    use Num::*;
    match (a, b) {
        (F(x), F(y)) => x == y,
        (D(x), D(y)) => x == y,
        (I(x), I(y)) => x == y,
        (U(x), U(y)) => x == y,
        (B(x), B(y)) => x == y,
        (I64(x), I64(y)) => x == y,
        (U64(x), U64(y)) => x == y,
        _ => false,
    }
}

fn mask_of(lanes: impl Iterator<Item = u32>) -> Words {
    let mut out = [0u32; 8];
    for l in lanes {
        if l < 128 {
            out[(l / 32) as usize] |= 1 << (l % 32);
        }
    }
    out
}

fn in_mask(mask: &[u32], lane: u32) -> bool {
    lane < 128 && mask[(lane / 32) as usize] & (1 << (lane % 32)) != 0
}

/// One wave intrinsic over the active lanes `lanes` (lane index, operand words; ascending):
/// each lane's result words, or the error that stops it.
pub(crate) fn evaluate(
    op: Intrinsic,
    kind: WaveKind,
    size: u32,
    lanes: &[(u32, [u32; WAVE_ARG_WORDS])],
) -> Vec<Result<Words, String>> {
    use Intrinsic as I;
    let n = kind.components as usize;
    let k = kind.scalar;
    let truth = |a: &[u32; WAVE_ARG_WORDS]| a[0] != 0;
    fn extra(a: &[u32; WAVE_ARG_WORDS]) -> &[u32] {
        &a[dxr_abi::WAVE_EXTRA_WORD..]
    }
    let active: Vec<u32> = lanes.iter().map(|(l, _)| *l).collect();
    let first = active.first().copied().unwrap_or(0);
    // The value of lane `l`, copied, when it is active.
    let value_of = |l: u32| -> Option<Words> {
        lanes.iter().find(|(m, _)| *m == l).map(|(_, a)| {
            let mut w = [0u32; 8];
            w.copy_from_slice(&a[..8]);
            w
        })
    };
    // Folds the lanes `pick` selects, per component.
    let reduce = |f: Fold, pick: &dyn Fn(u32) -> bool| -> Words {
        let mut out = [0u32; 8];
        for c in 0..n {
            let mut acc: Option<Num> = None;
            for (l, a) in lanes {
                if pick(*l) {
                    let v = read(k, a, c);
                    acc = Some(acc.map_or(v, |x| fold(f, x, v)));
                }
            }
            write(acc.unwrap_or(identity(f, k)), &mut out, c);
        }
        out
    };
    let fold_op = |op: Intrinsic| match op {
        I::WaveActiveSum | I::WavePrefixSum | I::WaveMultiPrefixSum => Fold::Sum,
        I::WaveActiveProduct | I::WavePrefixProduct | I::WaveMultiPrefixProduct => Fold::Product,
        I::WaveActiveMin => Fold::Min,
        I::WaveActiveMax => Fold::Max,
        I::WaveActiveBitAnd | I::WaveMultiPrefixBitAnd => Fold::And,
        I::WaveActiveBitOr | I::WaveMultiPrefixBitOr => Fold::Or,
        _ => Fold::Xor,
    };
    let word = |v: u32| {
        let mut w = [0u32; 8];
        w[0] = v;
        w
    };
    let read_lane = |target: u32, what: &str| -> Result<Words, String> {
        value_of(target).ok_or_else(|| {
            format!(
                "`{}` reads lane {target}{what}, which is not active here (active lanes: {}); D3D leaves the value undefined",
                op.name(),
                lane_list(&active)
            )
        })
    };
    let per_lane = |&(me, ref a): &(u32, [u32; WAVE_ARG_WORDS])| -> Result<Words, String> {
        {
            Ok(match op {
                I::WaveGetLaneCount => word(size),
                I::WaveGetLaneIndex => word(me),
                I::WaveIsFirstLane => word((me == first) as u32),
                I::WaveActiveAnyTrue => word(lanes.iter().any(|(_, a)| truth(a)) as u32),
                I::WaveActiveAllTrue => word(lanes.iter().all(|(_, a)| truth(a)) as u32),
                I::WaveActiveBallot => {
                    mask_of(lanes.iter().filter(|(_, a)| truth(a)).map(|(l, _)| *l))
                }
                I::WaveActiveCountBits => {
                    word(lanes.iter().filter(|(_, a)| truth(a)).count() as u32)
                }
                I::WavePrefixCountBits => {
                    word(lanes.iter().filter(|(l, a)| *l < me && truth(a)).count() as u32)
                }
                I::WaveMultiPrefixCountBits => word(
                    lanes
                        .iter()
                        .filter(|(l, b)| *l < me && in_mask(extra(a), *l) && truth(b))
                        .count() as u32,
                ),
                I::WaveReadLaneFirst => read_lane(first, "")?,
                I::WaveReadLaneAt => read_lane(extra(a)[0], "")?,
                I::WaveActiveAllEqual => {
                    let mut out = [0u32; 8];
                    for (c, o) in out.iter_mut().enumerate().take(n) {
                        let v0 = read(k, &lanes[0].1, c);
                        *o = lanes.iter().all(|(_, b)| equal(read(k, b, c), v0)) as u32;
                    }
                    out
                }
                I::WaveMatch => mask_of(
                    lanes
                        .iter()
                        .filter(|(_, b)| (0..n).all(|c| equal(read(k, b, c), read(k, a, c))))
                        .map(|(l, _)| *l),
                ),
                I::WaveActiveSum
                | I::WaveActiveProduct
                | I::WaveActiveMin
                | I::WaveActiveMax
                | I::WaveActiveBitAnd
                | I::WaveActiveBitOr
                | I::WaveActiveBitXor => reduce(fold_op(op), &|_| true),
                I::WavePrefixSum | I::WavePrefixProduct => reduce(fold_op(op), &|l| l < me),
                I::WaveMultiPrefixSum
                | I::WaveMultiPrefixProduct
                | I::WaveMultiPrefixBitAnd
                | I::WaveMultiPrefixBitOr
                | I::WaveMultiPrefixBitXor => {
                    let mask = extra(a);
                    reduce(fold_op(op), &|l| l < me && in_mask(mask, l))
                }
                I::QuadReadAcrossX => read_lane(me ^ 1, " (across X)")?,
                I::QuadReadAcrossY => read_lane(me ^ 2, " (across Y)")?,
                I::QuadReadAcrossDiagonal => read_lane(me ^ 3, " (across the diagonal)")?,
                I::QuadReadLaneAt => {
                    let q = extra(a)[0];
                    if q > 3 {
                        return Err(format!(
                            "`QuadReadLaneAt` reads quad lane {q}; a quad has lanes 0 to 3"
                        ));
                    }
                    read_lane((me & !3) | q, "")?
                }
                I::QuadAny | I::QuadAll => {
                    let mut quad = lanes.iter().filter(|(l, _)| l / 4 == me / 4);
                    word(if op == I::QuadAny {
                        quad.any(|(_, a)| truth(a))
                    } else {
                        quad.all(|(_, a)| truth(a))
                    } as u32)
                }
                _ => return Err(format!("`{}` is not a wave intrinsic", op.name())),
            })
        }
    };
    // The same result for every lane: computed once (a wave of 128 lanes would otherwise fold
    // 128 times).
    let uniform = matches!(
        op,
        I::WaveGetLaneCount
            | I::WaveActiveAnyTrue
            | I::WaveActiveAllTrue
            | I::WaveActiveBallot
            | I::WaveActiveCountBits
            | I::WaveReadLaneFirst
            | I::WaveActiveAllEqual
            | I::WaveActiveSum
            | I::WaveActiveProduct
            | I::WaveActiveMin
            | I::WaveActiveMax
            | I::WaveActiveBitAnd
            | I::WaveActiveBitOr
            | I::WaveActiveBitXor
    );
    if let (true, Some(l0)) = (uniform, lanes.first()) {
        return vec![per_lane(l0); lanes.len()];
    }
    // Exclusive prefixes in one pass, in lane order.
    if matches!(op, I::WavePrefixSum | I::WavePrefixProduct) {
        let f = fold_op(op);
        let mut acc: Vec<Num> = (0..n).map(|_| identity(f, k)).collect();
        return lanes
            .iter()
            .map(|(_, a)| {
                let mut out = [0u32; 8];
                for (c, x) in acc.iter_mut().enumerate() {
                    write(*x, &mut out, c);
                    *x = fold(f, *x, read(k, a, c));
                }
                Ok(out)
            })
            .collect();
    }
    if op == I::WavePrefixCountBits {
        let mut count = 0;
        return lanes
            .iter()
            .map(|(_, a)| {
                let w = word(count);
                count += truth(a) as u32;
                Ok(w)
            })
            .collect();
    }
    lanes.iter().map(per_lane).collect()
}

/// "0-3, 5" for a list of lanes.
fn lane_list(lanes: &[u32]) -> String {
    let mut parts = Vec::new();
    let mut i = 0;
    while i < lanes.len() {
        let mut j = i;
        while j + 1 < lanes.len() && lanes[j + 1] == lanes[j] + 1 {
            j += 1;
        }
        parts.push(if i == j {
            lanes[i].to_string()
        } else {
            format!("{}-{}", lanes[i], lanes[j])
        });
        i = j + 1;
    }
    if parts.is_empty() {
        "none".into()
    } else {
        parts.join(", ")
    }
}

host_fns! {
    /// Every wave and quad intrinsic. A thread that runs as a lane of a wave waits until its
    /// wave runs the intrinsic; any other invocation (the shaders `TraceRay` and
    /// `CallShader` start) is a wave of its own, lane 0 its only active lane.
    fn host_wave(ctx, inv, op: u32, kind: u32, site: *const u32, site_words: u32, args: *const u32, out: *mut u32)
        for Wave
    {
        // SAFETY: generated code passes `site_words` (at least 2) words on its stack.
        let site = unsafe { std::slice::from_raw_parts(site, site_words as usize) };
        let (file, offset) = match site {
            [.., f, o] => (*f, *o),
            _ => (0, 0),
        };
        let Some(intrinsic) = Intrinsic::from_u32(op).filter(|i| i.info().kind == IntrinsicKind::Wave) else {
            return inv.fail(format!("wave host call with an unknown operation {op}"));
        };
        if let Err(s) = stage_allowed(ctx, inv, intrinsic) {
            return s;
        }
        let Some(kind) = WaveKind::from_u32(kind) else {
            return inv.fail(format!("wave host call with an unknown operand kind {kind:#x}"));
        };
        // SAFETY: generated code passes an argument buffer of WAVE_ARG_WORDS words and a
        // result buffer of 8 on its stack.
        let args = unsafe { *(args as *const [u32; WAVE_ARG_WORDS]) };
        let out = unsafe { &mut *(out as *mut Words) };
        // SAFETY: `group` is null or points at the link of the coroutine running this thread.
        let link = unsafe { inv.group.as_ref() };
        let lane = link.and_then(|l| l.lane.map(|(lane, ex)| (l, lane, ex)));
        let result = match lane {
            Some((link, lane, ex)) if intrinsic != Intrinsic::WaveGetLaneCount => {
                wait_at_wave(
                    link,
                    ex,
                    lane,
                    Request { key: site.to_vec(), op: intrinsic, kind, args },
                );
                if link.aborted.get() {
                    return Fault::GroupAborted as u32;
                }
                ex.take_result(lane)
            }
            Some((_, _, ex)) => Ok([ex.size, 0, 0, 0, 0, 0, 0, 0]),
            None => {
                let mut r = evaluate(intrinsic, kind, inv.shared.wave_size, &[(0, args)]);
                r.pop().unwrap_or_else(|| Err("no result".into()))
            }
        };
        match result {
            Ok(words) => {
                *out = words;
                0
            }
            Err(msg) => {
                let mut t = inv.thread.borrow_mut();
                if t.error.is_none() {
                    t.error = Some(format!("{} shader `{}`: {msg}", stage_of(ctx), inv.shader));
                    t.error_at = Some(SourceOffset { file, offset });
                }
                Fault::Runtime as u32
            }
        }
    }

    /// A call into a function that reaches a wave intrinsic (no words: its return).
    fn host_wave_call(_ctx, inv, site: *const u32, site_words: u32) for WaveCall {
        // SAFETY: as in `host_wave`.
        let link = unsafe { inv.group.as_ref() };
        if let Some((lane, ex)) = link.and_then(|l| l.lane) {
            let mut l = ex.lanes[lane as usize].borrow_mut();
            if site_words == 0 {
                l.path.pop();
            } else {
                // SAFETY: generated code passes `site_words` words on its stack.
                let site = unsafe { std::slice::from_raw_parts(site, site_words as usize) };
                l.path.push(site.to_vec());
            }
        }
        0
    }
}
