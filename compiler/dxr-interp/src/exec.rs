//! Statements, places and expressions, executed.

use crate::value::{self, db, dd, fb, ff, kind_of, lanes_of, Val};
use crate::{Program, INVARIANT_FAULT};
use dxr_abi::{InvocationCtx, ResourceDesc, TraceRayArgs, ValueType};
use dxr_ir::{self as ir, ExprKind, MathFn, ScalarKind, Type};
use std::collections::HashMap;

/// `Err` is a nonzero status: a host function's fault, passed up as generated code does.
pub(crate) type R<T> = Result<T, u32>;

fn invariant<T>() -> R<T> {
    Err(INVARIANT_FAULT)
}

/// Where control goes after a statement.
enum Flow {
    Next,
    Break,
    Continue,
    Return,
}

/// A local's or parameter's storage: a value (scalars, 32-bit vectors, RayQuery handles) or
/// memory (everything else, and parameters passed by pointer).
#[derive(Clone, Copy)]
pub(crate) enum Slot {
    Var(Val),
    Ptr(*mut u8),
}

/// Whether values of this type live in a variable rather than memory (the JIT's SSA types).
fn in_var(t: &Type) -> bool {
    match t {
        Type::Scalar(_) | Type::RayQuery(_) => true,
        Type::Vector(k, _) => !k.is_64bit(),
        _ => false,
    }
}

/// How a matrix or vector is laid out in memory.
#[derive(Clone, Copy, PartialEq)]
enum Layout {
    Plain,
    /// A matrix in buffer memory stored column by column.
    Columns,
    /// A row of such a matrix: lanes `stride` bytes apart.
    Strided(usize),
}

enum Root {
    Local(usize),
    Param(usize),
}

enum Loc {
    Var(Root, Type, Option<Vec<u8>>),
    VarLane(Root, Type, u32),
    Mem {
        addr: *mut u8,
        valid: bool,
        comps: Option<Vec<u8>>,
        layout: Layout,
    },
}

struct Frame<'a> {
    f: &'a ir::Function,
    locals: Vec<Slot>,
    params: Vec<Slot>,
    /// Backing memory of the memory locals.
    _mem: Vec<Vec<u64>>,
    ret: *mut u8,
    /// Resource aliases: their descriptor and element slot.
    aliases: HashMap<u32, (*const ResourceDesc, u32)>,
    /// Enclosing loops that reach wave intrinsics: site and iteration.
    wave_loops: Vec<(ir::Span, u32)>,
    span: ir::Span,
}

pub(crate) struct Interp<'p> {
    p: &'p Program,
    m: &'p ir::Module,
    ctx: *mut InvocationCtx,
    constants: *mut u8,
}

fn zeroed(bytes: u32) -> Vec<u64> {
    vec![0u64; (bytes as usize).div_ceil(8).max(1)]
}

unsafe fn rd32(p: *const u8) -> u32 {
    unsafe { (p as *const u32).read_unaligned() }
}
unsafe fn rd64(p: *const u8) -> u64 {
    unsafe { (p as *const u64).read_unaligned() }
}
unsafe fn wr32(p: *mut u8, v: u32) {
    unsafe { (p as *mut u32).write_unaligned(v) }
}
unsafe fn wr64(p: *mut u8, v: u64) {
    unsafe { (p as *mut u64).write_unaligned(v) }
}

/// One lane of kind `k` in memory (`bool` is 4 bytes, nonzero true).
unsafe fn load_lane(k: ScalarKind, p: *const u8) -> u64 {
    unsafe {
        match k {
            ScalarKind::Bool => (rd32(p) != 0) as u64,
            _ if k.is_64bit() => rd64(p),
            _ => rd32(p) as u64,
        }
    }
}

unsafe fn store_lane(k: ScalarKind, v: u64, p: *mut u8) {
    unsafe {
        if k.is_64bit() {
            wr64(p, v)
        } else {
            wr32(p, v as u32)
        }
    }
}

unsafe fn copy(dst: *mut u8, src: *const u8, size: u32) {
    unsafe { std::ptr::copy(src, dst, (size & !3) as usize) }
}

unsafe fn zero_bytes(dst: *mut u8, size: u32) {
    unsafe { std::ptr::write_bytes(dst, 0, (size & !3) as usize) }
}

impl<'p> Interp<'p> {
    pub(crate) fn new(p: &'p Program, ctx: *mut InvocationCtx, constants: *mut u8) -> Self {
        Interp {
            p,
            m: &p.module,
            ctx,
            constants,
        }
    }

    fn host(&self) -> &dxr_abi::HostTable {
        // SAFETY: the runtime's context points at its host table for the whole invocation.
        unsafe { &*(*self.ctx).host }
    }

    fn status(s: u32) -> R<()> {
        if s == 0 {
            Ok(())
        } else {
            Err(s)
        }
    }

    /// Runs an entry point: statics, then the body.
    pub(crate) unsafe fn run_entry(
        &mut self,
        e: &ir::EntryPoint,
        payload: *mut u8,
        attributes: *mut u8,
    ) -> R<()> {
        let f = self.m.function(e.func);
        let mut params = Vec::new();
        for i in 0..f.params.len() {
            if e.stage == dxr_abi::Stage::Compute {
                let Some(input) = e.compute_inputs.get(i) else {
                    return invariant();
                };
                params.push(Slot::Ptr(unsafe {
                    payload.offset(input.offset() as isize)
                }));
            } else {
                params.push(Slot::Ptr(if i == 0 { payload } else { attributes }));
            }
        }
        let mut statics = Vec::new();
        if self.m.statics_size > 0 {
            statics = zeroed(self.m.statics_size);
            unsafe { (*self.ctx).statics = statics.as_mut_ptr() as *mut u8 };
            if let Some(init) = self.m.static_init {
                unsafe { self.call_function(init, &[], std::ptr::null_mut())? };
            }
        }
        let r = unsafe { self.run(f, params, std::ptr::null_mut()) };
        drop(statics);
        r
    }

    /// Calls function `id` with parameter slots (`args`) and a return slot.
    pub(crate) unsafe fn call_function(
        &mut self,
        id: ir::FuncId,
        args: &[Slot],
        ret: *mut u8,
    ) -> R<()> {
        let f = self.m.function(id);
        unsafe { self.run(f, args.to_vec(), ret) }
    }

    unsafe fn run(&mut self, f: &'p ir::Function, params: Vec<Slot>, ret: *mut u8) -> R<()> {
        let mut mem = Vec::new();
        let mut locals = Vec::new();
        for l in &f.locals {
            if in_var(&l.ty) {
                locals.push(Slot::Var(Val::zero(lanes_of(&l.ty))));
            } else {
                let mut b = zeroed(self.m.size_of(&l.ty).max(4));
                locals.push(Slot::Ptr(b.as_mut_ptr() as *mut u8));
                mem.push(b);
            }
        }
        let mut fr = Frame {
            f,
            locals,
            params,
            _mem: mem,
            ret,
            aliases: HashMap::new(),
            wave_loops: Vec::new(),
            span: f.span,
        };
        unsafe { self.block(&mut fr, &f.body)? };
        Ok(())
    }

    unsafe fn block(&mut self, fr: &mut Frame<'p>, b: &'p ir::Block) -> R<Flow> {
        for (s, span) in b {
            fr.span = *span;
            match unsafe { self.stmt(fr, s)? } {
                Flow::Next => {}
                other => return Ok(other),
            }
        }
        Ok(Flow::Next)
    }

    /// Counts one loop iteration against the thread's budget; at zero the runtime stops the
    /// thread, naming the loop.
    unsafe fn loop_tick(&mut self, site: ir::Span) -> R<()> {
        unsafe {
            let bp = (*self.ctx).loop_budget;
            let n = (*bp).wrapping_sub(1);
            *bp = n;
            if n == 0 {
                let s = (self.host().loop_limit)(self.ctx, site.file.0, site.start);
                return Err(if s == 0 { INVARIANT_FAULT } else { s });
            }
        }
        Ok(())
    }

    fn reaches_wave(&self, b: &ir::Block) -> bool {
        b.iter().any(|(s, _)| match s {
            ir::Stmt::Wave { op, .. } => op.needs_lanes(),
            ir::Stmt::Call(f, ..) => self.p.wave_funcs.get(f.0 as usize) == Some(&true),
            ir::Stmt::If(_, a, b) | ir::Stmt::Loop(a, b) => {
                self.reaches_wave(a) || self.reaches_wave(b)
            }
            _ => false,
        })
    }

    /// The wave site words of the statement being run (see `HostFn::Wave`).
    fn wave_site(fr: &Frame) -> Vec<u32> {
        let mut w = Vec::new();
        for (span, n) in &fr.wave_loops {
            w.extend([span.file.0, span.start, u32::MAX, *n]);
        }
        w.extend([fr.span.file.0, fr.span.start]);
        w
    }

    unsafe fn stmt(&mut self, fr: &mut Frame<'p>, s: &'p ir::Stmt) -> R<Flow> {
        use ir::Stmt as S;
        unsafe {
            match s {
                S::Store(p, v) => {
                    let v = self.expr(fr, *v)?;
                    self.write(fr, p, v)?;
                }
                S::Copy(d, s) if self.cbuffer_field(s).is_some() => {
                    let Some((row_major, ty)) = self.cbuffer_field(s) else {
                        return invariant();
                    };
                    let (sa, _, _) = self.address(fr, s)?;
                    let (da, dv, _) = self.address(fr, d)?;
                    if dv {
                        self.cbuffer_copy(&ty, sa, da, row_major)?;
                    }
                }
                S::Copy(d, s) => {
                    let (sa, sv, ty) = self.address(fr, s)?;
                    let (da, dv, _) = self.address(fr, d)?;
                    let size = self.m.size_of(&ty);
                    let (sb, db) = (self.in_buffer(s), self.in_buffer(d));
                    // A source element out of range reads as zeros.
                    if dv && !sv {
                        zero_bytes(da, size);
                    }
                    if sv && dv {
                        if (sb || db) && self.has_matrix(&ty) {
                            self.copy_typed(da, db, sa, sb, &ty, false);
                        } else {
                            copy(da, sa, size);
                        }
                    }
                }
                S::Zero(p) => {
                    let (loc, ty) = self.place(fr, p)?;
                    match loc {
                        Loc::Var(root, vt, None) => {
                            *self.var(fr, &root) = Slot::Var(Val::zero(lanes_of(&vt)));
                        }
                        Loc::Mem {
                            addr,
                            valid,
                            comps: None,
                            ..
                        } => {
                            if valid {
                                zero_bytes(addr, self.m.size_of(&ty));
                            }
                        }
                        _ => self.write(fr, p, Val::zero(lanes_of(&ty)))?,
                    }
                }
                S::If(c, t, e) => {
                    let c = self.expr(fr, *c)?;
                    let b = if c.l[0] & 1 != 0 { t } else { e };
                    return self.block(fr, b);
                }
                S::Loop(body, cont) => {
                    let site = fr.span;
                    let counted = self.reaches_wave(body) || self.reaches_wave(cont);
                    let at = fr.wave_loops.len();
                    if counted {
                        fr.wave_loops.push((site, 0));
                    }
                    let r = self.run_loop(fr, site, counted, at, body, cont);
                    if counted {
                        fr.wave_loops.truncate(at);
                    }
                    return r;
                }
                S::Break => return Ok(Flow::Break),
                S::Continue => return Ok(Flow::Continue),
                S::Return(v) => {
                    if let Some(v) = v {
                        let ty = fr.f.expr(*v).ty.clone();
                        let val = self.expr(fr, *v)?;
                        if fr.ret.is_null() {
                            return invariant();
                        }
                        self.store_value(&ty, val, fr.ret)?;
                    }
                    return Ok(Flow::Return);
                }
                S::ReturnAggregate(p) => {
                    if fr.ret.is_null() {
                        return invariant();
                    }
                    let (sa, sv, ty) = self.address(fr, p)?;
                    let size = self.m.size_of(&ty);
                    if sv {
                        copy(fr.ret, sa, size);
                    } else {
                        zero_bytes(fr.ret, size);
                    }
                    return Ok(Flow::Return);
                }
                S::BindResource {
                    alias,
                    first,
                    count,
                    index,
                } => {
                    let i = self.expr(fr, *index)?.l[0] as u32;
                    let slot = if i < *count {
                        (*first as i64) + i as i64
                    } else {
                        -1
                    };
                    let desc = (*self.ctx).resources.offset(slot as isize);
                    fr.aliases.insert(*alias, (desc, slot as u32));
                }
                S::Call(fid, args, result) => self.call(fr, *fid, args, *result)?,
                S::TraceRay(t) => self.trace_ray(fr, t)?,
                S::Barrier { sync, device } => {
                    let mode = (*sync as u32 * dxr_abi::barrier::SYNC)
                        | (*device as u32 * dxr_abi::barrier::DEVICE);
                    Self::status((self.host().barrier)(self.ctx, mode))?;
                }
                S::CounterAdd { buffer, delta, old } => {
                    let ir::GlobalKind::Resource { slot, .. } = self.m.global(*buffer).kind else {
                        return invariant();
                    };
                    let sv = self.slot_value(fr, slot);
                    let mut out = 0u32;
                    Self::status((self.host().counter_add)(
                        self.ctx,
                        sv,
                        *delta as u32,
                        &mut out,
                    ))?;
                    let p = ir::Place::root(ir::PlaceRoot::Local(*old));
                    self.write(fr, &p, Val::scalar(out as u64))?;
                }
                S::Printf { format, args } => {
                    let mut words = Vec::new();
                    for a in args {
                        words.push(self.expr(fr, *a)?.l[0]);
                    }
                    let Some(text) = self.m.strings.get(*format as usize) else {
                        return invariant();
                    };
                    static EMPTY: [u8; 1] = [0];
                    let ptr = if text.is_empty() {
                        EMPTY.as_ptr()
                    } else {
                        text.as_ptr()
                    };
                    Self::status((self.host().printf)(
                        self.ctx,
                        ptr,
                        text.len() as u32,
                        words.as_ptr(),
                        words.len() as u32,
                    ))?;
                }
                S::IgnoreHit => Self::status((self.host().ignore_hit)(self.ctx))?,
                S::AcceptHitAndEndSearch => {
                    Self::status((self.host().accept_hit_and_end_search)(self.ctx))?
                }
                S::ReportHit {
                    t,
                    kind,
                    attributes,
                    attr_type,
                    result,
                } => {
                    let tv = ff(self.expr(fr, *t)?.l[0]);
                    let kv = self.expr(fr, *kind)?.l[0] as u32;
                    let (a, _, _) = self.address(fr, attributes)?;
                    let size = self.m.size_of(&Type::Struct(*attr_type));
                    let mut out = 0u32;
                    Self::status((self.host().report_hit)(
                        self.ctx, tv, kv, a, size, &mut out,
                    ))?;
                    let p = ir::Place::root(ir::PlaceRoot::Local(*result));
                    self.write(fr, &p, Val::scalar((out != 0) as u64))?;
                }
                S::Wave {
                    op,
                    value,
                    extra,
                    result,
                } => {
                    let mut args = [0u32; dxr_abi::WAVE_ARG_WORDS];
                    let mut kind = dxr_abi::WaveKind {
                        scalar: dxr_abi::ElemScalar::Uint,
                        components: 0,
                    };
                    if let Some(e) = value {
                        let ty = fr.f.expr(*e).ty.clone();
                        let (Some(k), Some(n)) = (ty.scalar_kind(), ty.components()) else {
                            return invariant();
                        };
                        kind = dxr_abi::WaveKind {
                            scalar: k.elem(),
                            components: n,
                        };
                        let v = self.expr(fr, *e)?;
                        self.store_value(&ty, v, args.as_mut_ptr() as *mut u8)?;
                    }
                    if let Some(e) = extra {
                        let ty = fr.f.expr(*e).ty.clone();
                        let v = self.expr(fr, *e)?;
                        let at = (args.as_mut_ptr() as *mut u8).add(dxr_abi::WAVE_EXTRA_WORD * 4);
                        self.store_value(&ty, v, at)?;
                    }
                    let mut out = [0u32; 8];
                    let site = Self::wave_site(fr);
                    Self::status((self.host().wave)(
                        self.ctx,
                        *op as u32,
                        kind.to_u32(),
                        site.as_ptr(),
                        site.len() as u32,
                        args.as_ptr(),
                        out.as_mut_ptr(),
                    ))?;
                    let ty = fr.f.locals[result.0 as usize].ty.clone();
                    let v = self.load_value(&ty, out.as_ptr() as *const u8)?;
                    self.write(fr, &ir::Place::root(ir::PlaceRoot::Local(*result)), v)?;
                }
                S::CallShader {
                    index,
                    param,
                    param_type,
                } => {
                    let iv = self.expr(fr, *index)?.l[0] as u32;
                    let (a, _, _) = self.address(fr, param)?;
                    let size = self.m.size_of(&Type::Struct(*param_type));
                    let id = self.m.layout_id(*param_type);
                    Self::status((self.host().call_shader)(self.ctx, iv, a, size, id))?;
                }
                S::RayQuery {
                    handle,
                    op,
                    args,
                    accel,
                    ray,
                    result,
                } => {
                    let h = match handle {
                        Some(h) => self.expr(fr, *h)?.l[0] as u32,
                        None => u32::MAX,
                    };
                    let mut buf = [0u32; 12];
                    let mut w = 0;
                    if let Some(g) = accel {
                        let ir::GlobalKind::Resource { slot, .. } = self.m.global(*g).kind else {
                            return invariant();
                        };
                        buf[0] = self.slot_value(fr, slot);
                        w = 1;
                    }
                    for a in args {
                        if w >= buf.len() {
                            return invariant();
                        }
                        buf[w] = self.expr(fr, *a)?.l[0] as u32;
                        w += 1;
                    }
                    if let Some(r) = ray {
                        let (ra, _, _) = self.address(fr, r)?;
                        if w + 8 > buf.len() {
                            return invariant();
                        }
                        copy(buf.as_mut_ptr().add(w) as *mut u8, ra, 32);
                    }
                    let mut out = [0u32; 12];
                    let opv = op.map_or(u32::MAX, |o| o as u32);
                    Self::status((self.host().ray_query)(
                        self.ctx,
                        h,
                        opv,
                        buf.as_ptr(),
                        out.as_mut_ptr(),
                    ))?;
                    if let Some(l) = result {
                        let ty = fr.f.locals[l.0 as usize].ty.clone();
                        let v = self.load_value(&ty, out.as_ptr() as *const u8)?;
                        self.write(fr, &ir::Place::root(ir::PlaceRoot::Local(*l)), v)?;
                    }
                }
                S::HitObject(h) => self.hit_object(fr, h)?,
                S::RawStore(g, addr, value) => {
                    let vt = fr.f.expr(*value).ty.clone();
                    let a = self.expr(fr, *addr)?.l[0] as u32;
                    let v = self.expr(fr, *value)?;
                    let (ptr, ok) = self.raw_address(fr, *g, a, self.m.size_of(&vt))?;
                    if ok {
                        self.store_value(&vt, v, ptr)?;
                    }
                }
                S::Atomic(op, place, value, old) => {
                    let v = self.expr(fr, *value)?.l[0] as u32;
                    let (loc, ty) = self.place(fr, place)?;
                    let Loc::Mem {
                        addr,
                        valid,
                        comps: None,
                        ..
                    } = loc
                    else {
                        return invariant();
                    };
                    let signed = ty.scalar_kind() == Some(ScalarKind::Int);
                    let mut prev = 0u32;
                    if valid {
                        use std::sync::atomic::{AtomicI32, AtomicU32, Ordering::SeqCst};
                        let a = &*(addr as *const AtomicU32);
                        let ai = &*(addr as *const AtomicI32);
                        prev = match op {
                            ir::AtomicOp::Add => a.fetch_add(v, SeqCst),
                            ir::AtomicOp::Min if signed => ai.fetch_min(v as i32, SeqCst) as u32,
                            ir::AtomicOp::Min => a.fetch_min(v, SeqCst),
                            ir::AtomicOp::Max if signed => ai.fetch_max(v as i32, SeqCst) as u32,
                            ir::AtomicOp::Max => a.fetch_max(v, SeqCst),
                            ir::AtomicOp::And => a.fetch_and(v, SeqCst),
                            ir::AtomicOp::Or => a.fetch_or(v, SeqCst),
                            ir::AtomicOp::Xor => a.fetch_xor(v, SeqCst),
                            ir::AtomicOp::Exchange => a.swap(v, SeqCst),
                        };
                    }
                    if let Some(o) = old {
                        self.write(fr, o, Val::scalar(prev as u64))?;
                    }
                }
                S::AtomicCompareExchange(place, compare, value, old) => {
                    let c = self.expr(fr, *compare)?.l[0] as u32;
                    let v = self.expr(fr, *value)?.l[0] as u32;
                    let (loc, _) = self.place(fr, place)?;
                    let Loc::Mem {
                        addr,
                        valid,
                        comps: None,
                        ..
                    } = loc
                    else {
                        return invariant();
                    };
                    let mut prev = 0u32;
                    if valid {
                        use std::sync::atomic::{AtomicU32, Ordering::SeqCst};
                        let a = &*(addr as *const AtomicU32);
                        prev = match a.compare_exchange(c, v, SeqCst, SeqCst) {
                            Ok(x) | Err(x) => x,
                        };
                    }
                    if let Some(o) = old {
                        self.write(fr, o, Val::scalar(prev as u64))?;
                    }
                }
                S::TextureStore(g, coord, value) => {
                    let c = self.expr(fr, *coord)?;
                    let v = self.expr(fr, *value)?;
                    let (addr, inb, vt) = self.texel(fr, *g, &c)?;
                    if inb {
                        self.store_value(&vt, v, addr)?;
                    }
                }
            }
        }
        Ok(Flow::Next)
    }

    #[allow(clippy::too_many_arguments)]
    unsafe fn run_loop(
        &mut self,
        fr: &mut Frame<'p>,
        site: ir::Span,
        counted: bool,
        at: usize,
        body: &'p ir::Block,
        cont: &'p ir::Block,
    ) -> R<Flow> {
        unsafe {
            loop {
                self.loop_tick(site)?;
                if counted {
                    fr.wave_loops[at].1 = fr.wave_loops[at].1.wrapping_add(1);
                }
                match self.block(fr, body)? {
                    Flow::Break => return Ok(Flow::Next),
                    Flow::Return => return Ok(Flow::Return),
                    Flow::Next | Flow::Continue => {}
                }
                // `continue` inside the continuing block starts it again.
                loop {
                    match self.block(fr, cont)? {
                        Flow::Break => return Ok(Flow::Next),
                        Flow::Return => return Ok(Flow::Return),
                        Flow::Continue => continue,
                        Flow::Next => break,
                    }
                }
            }
        }
    }

    unsafe fn call(
        &mut self,
        fr: &mut Frame<'p>,
        fid: ir::FuncId,
        args: &'p [ir::Arg],
        result: Option<ir::LocalId>,
    ) -> R<()> {
        let callee = self.m.function(fid);
        let mut ret = if callee.ret != Type::Void {
            zeroed(self.m.size_of(&callee.ret).max(4))
        } else {
            Vec::new()
        };
        let mut temps: Vec<Vec<u64>> = Vec::new();
        let mut slots = Vec::new();
        let mut copy_back = Vec::new();
        unsafe {
            for (p, a) in callee.params.iter().zip(args) {
                match a {
                    ir::Arg::Value(e) => {
                        let v = self.expr(fr, *e)?;
                        if in_var(&p.ty) {
                            slots.push(Slot::Var(v));
                        } else {
                            // A matrix or 64-bit vector: the callee gets its own copy.
                            let mut t = zeroed(self.m.size_of(&p.ty));
                            self.store_value(&p.ty, v, t.as_mut_ptr() as *mut u8)?;
                            slots.push(Slot::Ptr(t.as_mut_ptr() as *mut u8));
                            temps.push(t);
                        }
                    }
                    ir::Arg::Aggregate(place) | ir::Arg::Ref(place) => {
                        let size = self.m.size_of(&p.ty);
                        let mut t = zeroed(size.max(4));
                        let tmp = t.as_mut_ptr() as *mut u8;
                        let copy_in =
                            matches!(a, ir::Arg::Aggregate(_)) || p.kind == ir::ParamKind::InOut;
                        if copy_in {
                            if p.ty.is_value() {
                                let v = self.read(fr, place)?;
                                self.store_value(&p.ty, v, tmp)?;
                            } else {
                                let (sa, sv, _) = self.address(fr, place)?;
                                if sv {
                                    copy(tmp, sa, size);
                                }
                            }
                        }
                        if matches!(a, ir::Arg::Ref(_)) {
                            copy_back.push((place, p.ty.clone(), tmp));
                        }
                        slots.push(Slot::Ptr(tmp));
                        temps.push(t);
                    }
                }
            }
            let waves = self.p.wave_funcs.get(fid.0 as usize) == Some(&true);
            if waves {
                let site = Self::wave_site(fr);
                Self::status((self.host().wave_call)(
                    self.ctx,
                    site.as_ptr(),
                    site.len() as u32,
                ))?;
            }
            let rp = if ret.is_empty() {
                std::ptr::null_mut()
            } else {
                ret.as_mut_ptr() as *mut u8
            };
            self.run(callee, slots, rp)?;
            if waves {
                Self::status((self.host().wave_call)(self.ctx, std::ptr::null(), 0))?;
            }
            for (place, ty, tmp) in copy_back {
                if ty.is_value() {
                    let v = self.load_value(&ty, tmp)?;
                    self.write(fr, place, v)?;
                } else {
                    let (da, dv, _) = self.address(fr, place)?;
                    if dv {
                        copy(da, tmp, self.m.size_of(&ty));
                    }
                }
            }
            if let Some(l) = result {
                let ty = callee.ret.clone();
                let place = ir::Place::root(ir::PlaceRoot::Local(l));
                if ty.is_value() {
                    let v = self.load_value(&ty, rp)?;
                    self.write(fr, &place, v)?;
                } else {
                    let (da, _, _) = self.address(fr, &place)?;
                    copy(da, rp, self.m.size_of(&ty));
                }
            }
        }
        drop(temps);
        Ok(())
    }

    /// A hit object operation, with the buffers generated code passes (see the JIT's).
    unsafe fn hit_object(&mut self, fr: &mut Frame<'p>, h: &'p ir::HitObjectCall) -> R<()> {
        let mut buf = [0u32; 16];
        let mut w = 0;
        if let Some(g) = h.accel {
            let ir::GlobalKind::Resource { slot, .. } = self.m.global(g).kind else {
                return invariant();
            };
            buf[0] = self.slot_value(fr, slot);
            w = 1;
        }
        for a in &h.args {
            if w >= buf.len() {
                return invariant();
            }
            buf[w] = self.expr(fr, *a)?.l[0] as u32;
            w += 1;
        }
        unsafe {
            if let Some(r) = &h.ray {
                let (ra, _, _) = self.address(fr, r)?;
                if w + 8 > buf.len() {
                    return invariant();
                }
                copy(buf.as_mut_ptr().add(w) as *mut u8, ra, 32);
            }
            let hit = match &h.hit {
                Some(p) => self.address(fr, p)?.0,
                None => std::ptr::null_mut(),
            };
            let (data, size, id) = match &h.data {
                Some((p, s)) => (
                    self.address(fr, p)?.0,
                    self.m.size_of(&Type::Struct(*s)),
                    self.m.layout_id(*s),
                ),
                None => (std::ptr::null_mut(), 0, 0),
            };
            let mut out = [0u32; 1];
            Self::status((self.host().hit_object)(
                self.ctx,
                h.op as u32,
                hit,
                buf.as_ptr(),
                data,
                size,
                id,
                out.as_mut_ptr(),
            ))?;
            if let Some(l) = h.result {
                let ty = fr.f.locals[l.0 as usize].ty.clone();
                let v = self.load_value(&ty, out.as_ptr() as *const u8)?;
                self.write(fr, &ir::Place::root(ir::PlaceRoot::Local(l)), v)?;
            }
        }
        Ok(())
    }

    unsafe fn trace_ray(&mut self, fr: &mut Frame<'p>, t: &'p ir::TraceRay) -> R<()> {
        let ir::GlobalKind::Resource { slot, .. } = self.m.global(t.accel).kind else {
            return invariant();
        };
        let mut a = TraceRayArgs {
            ray_flags: self.expr(fr, t.flags)?.l[0] as u32,
            instance_mask: self.expr(fr, t.mask)?.l[0] as u32,
            ray_contribution: self.expr(fr, t.contribution)?.l[0] as u32,
            geometry_multiplier: self.expr(fr, t.multiplier)?.l[0] as u32,
            miss_index: self.expr(fr, t.miss)?.l[0] as u32,
            ..Default::default()
        };
        a.accel_slot = self.slot_value(fr, slot);
        a.payload_size = self.m.size_of(&Type::Struct(t.payload_type));
        a.payload_type = self.m.layout_id(t.payload_type);
        unsafe {
            let (ra, _, _) = self.address(fr, &t.ray)?;
            copy(&mut a.ray as *mut _ as *mut u8, ra, 32);
            let (pa, _, _) = self.address(fr, &t.payload)?;
            Self::status((self.host().trace_ray)(self.ctx, &a, pa))
        }
    }

    // ---- resources ----

    fn resource_desc(&self, fr: &Frame, slot: u32) -> *const ResourceDesc {
        // SAFETY: `resources[-1]` is always the null descriptor, and every slot the module
        // names is bound (the runtime checks the library's bindings).
        unsafe {
            if slot & dxr_abi::RESOURCE_ALIAS_BIT != 0 {
                return match fr.aliases.get(&slot) {
                    Some((d, _)) => *d,
                    None => (*self.ctx).resources.offset(-1),
                };
            }
            (*self.ctx).resources.add(slot as usize)
        }
    }

    /// A binding slot for host calls: constant, or an alias's element (−1 when none).
    fn slot_value(&self, fr: &Frame, slot: u32) -> u32 {
        if slot & dxr_abi::RESOURCE_ALIAS_BIT == 0 {
            return slot;
        }
        fr.aliases.get(&slot).map_or(u32::MAX, |(_, s)| *s)
    }

    /// `size` bytes at byte `addr` of a byte-address buffer: their address and whether they
    /// are inside it.
    unsafe fn raw_address(
        &self,
        fr: &Frame,
        g: ir::GlobalId,
        addr: u32,
        size: u32,
    ) -> R<(*mut u8, bool)> {
        let ir::GlobalKind::Resource { slot, .. } = self.m.global(g).kind else {
            return invariant();
        };
        let d = unsafe { &*self.resource_desc(fr, slot) };
        let ok = addr as u64 + size as u64 <= d.len;
        Ok((d.data.wrapping_add(if ok { addr as usize } else { 0 }), ok))
    }

    /// Texel `coord` of texture `g`: its address, whether it is inside, the texel type.
    unsafe fn texel(&self, fr: &Frame, g: ir::GlobalId, c: &Val) -> R<(*mut u8, bool, Type)> {
        use ir::ResourceType as RT;
        let (slot, k, n, layered) = match &self.m.global(g).kind {
            ir::GlobalKind::Resource {
                slot,
                ty: RT::RwTexture2D(k, n) | RT::Texture2D(k, n),
            } => (*slot, *k, *n, false),
            ir::GlobalKind::Resource {
                slot,
                ty: RT::Texture(_, k, n, _),
            } => (*slot, *k, *n, true),
            _ => return invariant(),
        };
        let d = unsafe { &*self.resource_desc(fr, slot) };
        let (x, y) = (c.l[0] as u32, c.l[1] as u32);
        let mut inb = x < d.width && y < d.height;
        let row = if layered {
            let z = c.l[2] as u32;
            inb &= z < d.depth;
            (z as u64)
                .wrapping_mul(d.height as u64)
                .wrapping_add(y as u64)
        } else {
            y as u64
        };
        let idx = row.wrapping_mul(d.width as u64).wrapping_add(x as u64);
        let bytes = if inb { idx * 4 * n as u64 } else { 0 };
        Ok((d.data.wrapping_add(bytes as usize), inb, Type::vec(k, n)))
    }

    fn texture_sampler_slots(&self, t: ir::GlobalId, s: ir::GlobalId) -> R<(u32, u32)> {
        match (&self.m.global(t).kind, &self.m.global(s).kind) {
            (
                ir::GlobalKind::Resource { slot: ts, .. },
                ir::GlobalKind::Resource { slot: ss, .. },
            ) => Ok((*ts, *ss)),
            _ => invariant(),
        }
    }

    // ---- places ----

    fn var<'f>(&self, fr: &'f mut Frame, r: &Root) -> &'f mut Slot {
        match r {
            Root::Local(i) => &mut fr.locals[*i],
            Root::Param(i) => &mut fr.params[*i],
        }
    }

    fn var_val(fr: &Frame, r: &Root) -> Val {
        match match r {
            Root::Local(i) => fr.locals[*i],
            Root::Param(i) => fr.params[*i],
        } {
            Slot::Var(v) => v,
            Slot::Ptr(_) => Val::zero(1),
        }
    }

    fn root_type(&self, fr: &Frame, r: ir::PlaceRoot) -> Type {
        match r {
            ir::PlaceRoot::Local(l) => fr.f.locals[l.0 as usize].ty.clone(),
            ir::PlaceRoot::Param(i) => fr.f.params[i as usize].ty.clone(),
            ir::PlaceRoot::Global(g) => match &self.m.global(g).kind {
                ir::GlobalKind::CBufferField { ty, .. }
                | ir::GlobalKind::Static { ty, .. }
                | ir::GlobalKind::Constant { ty, .. }
                | ir::GlobalKind::GroupShared { ty, .. } => ty.clone(),
                ir::GlobalKind::Resource { ty, .. } => Type::Resource(ty.clone()),
            },
        }
    }

    /// Resolves a place to its storage and the type it denotes.
    unsafe fn place(&mut self, fr: &mut Frame<'p>, p: &ir::Place) -> R<(Loc, Type)> {
        let mut ty = self.root_type(fr, p.root);
        let mut in_buffer = false;
        let mut field_row_major = false;
        let mut layout = Layout::Plain;
        let mut dyn_bound: Option<u32> = None;
        let mut valid = true;
        let slot = match p.root {
            ir::PlaceRoot::Local(l) => Some((Root::Local(l.0 as usize), fr.locals[l.0 as usize])),
            ir::PlaceRoot::Param(i) => Some((Root::Param(i as usize), fr.params[i as usize])),
            ir::PlaceRoot::Global(_) => None,
        };
        let mut addr: *mut u8 = match slot {
            Some((root, Slot::Var(_))) => {
                let comps = match p.path.as_slice() {
                    [] => None,
                    [ir::PlaceElem::Components(c)] => Some(c.clone()),
                    [ir::PlaceElem::Lane(ix)] => {
                        let i = self.expr(fr, *ix)?.l[0] as u32;
                        let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
                        return Ok((Loc::VarLane(root, ty, i), Type::Scalar(k)));
                    }
                    _ => return invariant(),
                };
                let rty = match &comps {
                    Some(c) => {
                        Type::vec(ty.scalar_kind().unwrap_or(ScalarKind::Float), c.len() as u8)
                    }
                    None => ty.clone(),
                };
                return Ok((Loc::Var(root, ty, comps), rty));
            }
            Some((_, Slot::Ptr(a))) => a,
            None => {
                let ir::PlaceRoot::Global(g) = p.root else {
                    return invariant();
                };
                match &self.m.global(g).kind {
                    ir::GlobalKind::CBufferField { slot, offset, .. } => {
                        let d = unsafe { &*self.resource_desc(fr, *slot) };
                        d.data.wrapping_add(*offset as usize)
                    }
                    ir::GlobalKind::Resource {
                        slot,
                        ty: ir::ResourceType::Buffer { .. },
                    } => {
                        let d = unsafe { &*self.resource_desc(fr, *slot) };
                        dyn_bound = Some(d.width);
                        d.data
                    }
                    ir::GlobalKind::Static { offset, .. } => unsafe {
                        (*self.ctx).statics.wrapping_add(*offset as usize)
                    },
                    ir::GlobalKind::Constant { offset, .. } => {
                        self.constants.wrapping_add(*offset as usize)
                    }
                    ir::GlobalKind::GroupShared { offset, .. } => unsafe {
                        (*self.ctx).groupshared.wrapping_add(*offset as usize)
                    },
                    ir::GlobalKind::Resource {
                        ty: ir::ResourceType::ByteAddress { .. },
                        ..
                    } => {
                        let Some(ir::PlaceElem::Byte(o)) = p.path.first() else {
                            return invariant();
                        };
                        let o = self.expr(fr, *o)?.l[0] as u32;
                        let (ptr, ok) = unsafe { self.raw_address(fr, g, o, 4)? };
                        valid = ok;
                        ty = Type::UINT;
                        ptr
                    }
                    ir::GlobalKind::Resource {
                        ty:
                            ir::ResourceType::RwTexture2D(..) | ir::ResourceType::Texture(_, _, _, true),
                        ..
                    } => {
                        let Some(ir::PlaceElem::Texel(c)) = p.path.first() else {
                            return invariant();
                        };
                        let c = self.expr(fr, *c)?;
                        let (a, inb, texel) = unsafe { self.texel(fr, g, &c)? };
                        valid = inb;
                        ty = texel;
                        a
                    }
                    ir::GlobalKind::Resource { .. } => return invariant(),
                }
            }
        };
        let mut comps = None;
        for e in &p.path {
            match e {
                ir::PlaceElem::Texel(_) | ir::PlaceElem::Byte(_) => {}
                ir::PlaceElem::Base(b) => ty = Type::Struct(*b),
                ir::PlaceElem::Field(i) => {
                    let Type::Struct(s) = ty else {
                        return invariant();
                    };
                    addr = addr.wrapping_add(self.m.field_offset(s, *i) as usize);
                    field_row_major = self.m.row_major_fields.contains(&(s.0, *i));
                    ty = self.m.struct_def(s).fields[*i as usize].1.clone();
                }
                ir::PlaceElem::Index(ix) | ir::PlaceElem::Lane(ix) if layout != Layout::Plain => {
                    let (elem, n, step) = match (&ty, layout) {
                        (Type::Matrix(k, r, c), Layout::Columns) => {
                            (Type::vec(*k, *c), *r as u32, k.size() as usize)
                        }
                        (Type::Vector(k, n), Layout::Strided(st)) => {
                            (Type::Scalar(*k), *n as u32, st)
                        }
                        _ => return invariant(),
                    };
                    let i = self.expr(fr, *ix)?.l[0] as u32;
                    let inb = i < n;
                    addr = addr.wrapping_add(if inb { i as usize * step } else { 0 });
                    valid &= inb;
                    layout = match (&ty, layout) {
                        (Type::Matrix(k, r, _), Layout::Columns) => {
                            Layout::Strided(k.size() as usize * *r as usize)
                        }
                        _ => Layout::Plain,
                    };
                    ty = elem;
                    continue;
                }
                ir::PlaceElem::Index(ix) | ir::PlaceElem::Lane(ix) => {
                    if matches!(ty, Type::Resource(ir::ResourceType::Buffer { .. })) {
                        in_buffer = true;
                    }
                    let (elem, n) = match ty {
                        Type::Array(elem, n) => (*elem, n),
                        Type::Matrix(k, r, c) => (Type::vec(k, c), r as u32),
                        Type::Vector(k, n) => (Type::Scalar(k), n as u32),
                        Type::Resource(ir::ResourceType::Buffer { elem, .. }) => (*elem, 0),
                        _ => return invariant(),
                    };
                    let i = self.expr(fr, *ix)?.l[0] as u32;
                    let inb = match dyn_bound.take() {
                        Some(count) => i < count,
                        None => i < n,
                    };
                    let stride = self.m.size_of(&elem) as usize;
                    addr = addr.wrapping_add(if inb { i as usize * stride } else { 0 });
                    valid &= inb;
                    ty = elem;
                }
                ir::PlaceElem::Components(c) => {
                    let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
                    comps = Some(c.clone());
                    ty = Type::vec(k, c.len() as u8);
                }
            }
            if in_buffer && layout == Layout::Plain && !field_row_major {
                if let Type::Matrix(..) = ty {
                    layout = Layout::Columns;
                }
            }
        }
        Ok((
            Loc::Mem {
                addr,
                valid,
                comps,
                layout,
            },
            ty,
        ))
    }

    unsafe fn read(&mut self, fr: &mut Frame<'p>, p: &ir::Place) -> R<Val> {
        let (loc, ty) = unsafe { self.place(fr, p)? };
        if let (
            Type::Matrix(k, r, c),
            Loc::Mem {
                addr,
                valid,
                layout,
                ..
            },
        ) = (&ty, &loc)
        {
            let (k, r, c) = (*k, *r as usize, *c as usize);
            let w = k.size() as usize;
            let mut out = Val::zero((r * c) as u8);
            let cbuffer = match p.root {
                ir::PlaceRoot::Global(g) => match self.m.global(g).kind {
                    ir::GlobalKind::CBufferField { row_major, .. } => Some(row_major),
                    _ => None,
                },
                _ => None,
            };
            unsafe {
                if let (Some(row_major), Layout::Plain) = (cbuffer, *layout) {
                    // Constant-buffer packing: one 16-byte register per row or column.
                    for i in 0..r {
                        for j in 0..c {
                            let o = if row_major {
                                i * 16 + j * 4
                            } else {
                                j * 16 + i * 4
                            };
                            out.l[i * c + j] = load_lane(k, addr.add(o));
                        }
                    }
                } else if *valid {
                    for i in 0..r {
                        for j in 0..c {
                            let at = matrix_offset(*layout, i, j, r, c, w);
                            out.l[i * c + j] = load_lane(k, addr.add(at));
                        }
                    }
                }
            }
            return Ok(out);
        }
        Ok(match loc {
            Loc::Var(root, vt, comps) => {
                let v = Self::var_val(fr, &root);
                match comps {
                    None => v,
                    Some(c) => swizzle(&v, &vt, &c),
                }
            }
            Loc::VarLane(root, vt, i) => {
                let v = Self::var_val(fr, &root);
                let mut r = Val::zero(1);
                if i < vt.components().unwrap_or(1) as u32 {
                    r.l[0] = v.l[i as usize];
                }
                r
            }
            Loc::Mem {
                addr,
                valid,
                comps,
                layout,
            } => {
                if !valid {
                    return Ok(Val::zero(lanes_of(&ty)));
                }
                let k = kind_of(&ty);
                let lanes: Vec<u64> = lane_offsets(&ty, comps.as_deref(), layout)
                    .into_iter()
                    // SAFETY: the place resolved to memory of its type.
                    .map(|o| unsafe { load_lane(k, addr.add(o)) })
                    .collect();
                Val::from_lanes(&lanes)
            }
        })
    }

    unsafe fn write(&mut self, fr: &mut Frame<'p>, p: &ir::Place, v: Val) -> R<()> {
        let (loc, ty) = unsafe { self.place(fr, p)? };
        if let (
            Type::Matrix(k, r, c),
            Loc::Mem {
                addr,
                valid,
                layout,
                ..
            },
        ) = (&ty, &loc)
        {
            let (k, r, c) = (*k, *r as usize, *c as usize);
            let w = k.size() as usize;
            if *valid {
                unsafe {
                    for i in 0..r {
                        for j in 0..c {
                            let at = matrix_offset(*layout, i, j, r, c, w);
                            store_lane(k, v.l[i * c + j], addr.add(at));
                        }
                    }
                }
            }
            return Ok(());
        }
        match loc {
            Loc::VarLane(root, vt, i) => {
                let mut cur = Self::var_val(fr, &root);
                if i < vt.components().unwrap_or(1) as u32 {
                    cur.l[i as usize] = v.l[0];
                }
                *self.var(fr, &root) = Slot::Var(cur);
            }
            Loc::Var(root, _, comps) => {
                let new = match comps {
                    None => v,
                    Some(c) => {
                        let mut cur = Self::var_val(fr, &root);
                        for (j, ci) in c.iter().enumerate() {
                            cur.l[*ci as usize] = v.l[j];
                        }
                        cur
                    }
                };
                *self.var(fr, &root) = Slot::Var(new);
            }
            Loc::Mem {
                addr,
                valid,
                comps,
                layout,
            } => {
                if !valid {
                    return Ok(());
                }
                let k = kind_of(&ty);
                for (j, o) in lane_offsets(&ty, comps.as_deref(), layout)
                    .into_iter()
                    .enumerate()
                {
                    // SAFETY: the place resolved to memory of its type.
                    unsafe { store_lane(k, v.l[j], addr.add(o)) };
                }
            }
        }
        Ok(())
    }

    /// The address of an aggregate place, whether its indices were in range, and its type.
    unsafe fn address(&mut self, fr: &mut Frame<'p>, p: &ir::Place) -> R<(*mut u8, bool, Type)> {
        match unsafe { self.place(fr, p)? } {
            (
                Loc::Mem {
                    addr,
                    valid,
                    comps: None,
                    ..
                },
                ty,
            ) => Ok((addr, valid, ty)),
            _ => invariant(),
        }
    }

    // ---- memory ----

    /// A value of type `t` from private layout at `addr` (lanes of 32-bit kinds 4 bytes
    /// apart, of 64-bit kinds 8).
    unsafe fn load_value(&self, t: &Type, addr: *const u8) -> R<Val> {
        let k = kind_of(t);
        let n = lanes_of(t);
        if n == 0 {
            return invariant();
        }
        let w = k.size() as usize;
        let mut v = Val::zero(n);
        for i in 0..n as usize {
            v.l[i] = unsafe { load_lane(k, addr.add(i * w)) };
        }
        Ok(v)
    }

    unsafe fn store_value(&self, t: &Type, v: Val, addr: *mut u8) -> R<()> {
        let k = kind_of(t);
        let n = lanes_of(t);
        if n == 0 {
            return invariant();
        }
        let w = k.size() as usize;
        for i in 0..n as usize {
            unsafe { store_lane(k, v.l[i], addr.add(i * w)) };
        }
        Ok(())
    }

    fn in_buffer(&self, p: &ir::Place) -> bool {
        matches!(p.root, ir::PlaceRoot::Global(g) if matches!(
            self.m.global(g).kind,
            ir::GlobalKind::Resource { ty: ir::ResourceType::Buffer { .. }, .. }
        ))
    }

    fn has_matrix(&self, t: &Type) -> bool {
        match t {
            Type::Matrix(..) => true,
            Type::Array(e, _) => self.has_matrix(e),
            Type::Struct(s) => self
                .m
                .struct_def(*s)
                .fields
                .iter()
                .any(|(_, f)| self.has_matrix(f)),
            _ => false,
        }
    }

    /// Copies an aggregate between buffer memory and private memory, transposing the
    /// column-major matrices inside (those not `row_major`).
    unsafe fn copy_typed(
        &self,
        dst: *mut u8,
        dst_buf: bool,
        src: *const u8,
        src_buf: bool,
        ty: &Type,
        row_major: bool,
    ) {
        unsafe {
            match ty {
                Type::Struct(s) => {
                    for (i, (_, ft)) in self.m.struct_def(*s).fields.iter().enumerate() {
                        let o = self.m.field_offset(*s, i as u32) as usize;
                        let rm = self.m.row_major_fields.contains(&(s.0, i as u32));
                        self.copy_typed(dst.add(o), dst_buf, src.add(o), src_buf, ft, rm);
                    }
                }
                Type::Array(e, n) if self.has_matrix(e) => {
                    let stride = self.m.size_of(e) as usize;
                    for i in 0..*n as usize {
                        let o = i * stride;
                        self.copy_typed(dst.add(o), dst_buf, src.add(o), src_buf, e, row_major);
                    }
                }
                Type::Matrix(k, r, c) if !row_major && src_buf != dst_buf => {
                    let (r, c, w) = (*r as usize, *c as usize, k.size() as usize);
                    for i in 0..r {
                        for j in 0..c {
                            let (row, col) = ((i * c + j) * w, (j * r + i) * w);
                            let (so, d) = if dst_buf { (row, col) } else { (col, row) };
                            store_lane(*k, load_lane(*k, src.add(so)), dst.add(d));
                        }
                    }
                }
                t => copy(dst, src, self.m.size_of(t)),
            }
        }
    }

    fn cbuffer_field(&self, p: &ir::Place) -> Option<(bool, Type)> {
        match (p.root, p.path.is_empty()) {
            (ir::PlaceRoot::Global(g), true) => match &self.m.global(g).kind {
                ir::GlobalKind::CBufferField { row_major, ty, .. }
                    if matches!(ty, Type::Struct(_) | Type::Array(..)) =>
                {
                    Some((*row_major, ty.clone()))
                }
                _ => None,
            },
            _ => None,
        }
    }

    /// Copies a value from constant-buffer layout to private layout.
    unsafe fn cbuffer_copy(
        &self,
        ty: &Type,
        src: *const u8,
        dst: *mut u8,
        row_major: bool,
    ) -> R<()> {
        unsafe {
            let word = |s: usize, d: usize| wr32(dst.add(d), rd32(src.add(s)));
            match ty {
                Type::Scalar(_) | Type::Vector(..) => {
                    for i in 0..(self.m.size_of(ty) / 4) as usize {
                        word(i * 4, i * 4);
                    }
                }
                Type::Matrix(_, r, c) => {
                    let (r, c) = (*r as usize, *c as usize);
                    for i in 0..r {
                        for j in 0..c {
                            let s = if row_major {
                                i * 16 + j * 4
                            } else {
                                j * 16 + i * 4
                            };
                            word(s, (i * c + j) * 4);
                        }
                    }
                }
                Type::Array(e, n) => {
                    let Some((es, _)) = self.m.cbuffer_size(e, row_major) else {
                        return invariant();
                    };
                    let stride = (es.div_ceil(16) * 16) as usize;
                    let ps = self.m.size_of(e) as usize;
                    for i in 0..*n as usize {
                        self.cbuffer_copy(e, src.add(i * stride), dst.add(i * ps), row_major)?;
                    }
                }
                Type::Struct(s) => {
                    let Some(offsets) = self.m.cbuffer_field_offsets(*s, row_major) else {
                        return invariant();
                    };
                    for (i, ((_, ft), co)) in
                        self.m.struct_def(*s).fields.iter().zip(offsets).enumerate()
                    {
                        let po = self.m.field_offset(*s, i as u32) as usize;
                        self.cbuffer_copy(ft, src.add(co as usize), dst.add(po), row_major)?;
                    }
                }
                _ => return invariant(),
            }
        }
        Ok(())
    }

    // ---- expressions ----

    fn math1(&self, op: dxr_abi::MathOp, x: f32) -> f32 {
        (self.host().math1)(op as u32, x)
    }

    fn math2(&self, op: dxr_abi::MathOp, x: f32, y: f32) -> f32 {
        (self.host().math2)(op as u32, x, y)
    }

    unsafe fn expr(&mut self, fr: &mut Frame<'p>, id: ir::ExprId) -> R<Val> {
        let f = fr.f;
        let e = f.expr(id);
        let ty = &e.ty;
        let k = kind_of(ty);
        let n = lanes_of(ty);
        unsafe {
            Ok(match &e.kind {
                ExprKind::Literal(l) => Val::scalar(match l {
                    ir::Literal::Bool(b) => *b as u64,
                    ir::Literal::Int(i) => *i as u32 as u64,
                    ir::Literal::Uint(u) => *u as u64,
                    ir::Literal::Float(x) => fb(*x),
                    ir::Literal::Int64(i) => *i as u64,
                    ir::Literal::Uint64(u) => *u,
                    ir::Literal::Double(d) => db(*d),
                }),
                ExprKind::Load(p) => self.read(fr, p)?,
                ExprKind::Compose(parts) => {
                    let mut lanes = Vec::new();
                    for p in parts {
                        let v = self.expr(fr, *p)?;
                        lanes.extend_from_slice(v.lanes());
                    }
                    Val::from_lanes(&lanes)
                }
                ExprKind::Splat(v) => {
                    let x = self.expr(fr, *v)?.l[0];
                    Val::from_lanes(&vec![x; n as usize])
                }
                ExprKind::Swizzle(v, pat) => {
                    let st = f.expr(*v).ty.clone();
                    let x = self.expr(fr, *v)?;
                    swizzle(&x, &st, pat)
                }
                ExprKind::Unary(op, v) => {
                    let mut x = self.expr(fr, *v)?;
                    for l in &mut x.l[..x.n as usize] {
                        *l = value::unary(*op, k, *l);
                    }
                    x
                }
                ExprKind::Binary(op, a, b) => {
                    let ok = kind_of(&f.expr(*a).ty);
                    let x = self.expr(fr, *a)?;
                    let y = self.expr(fr, *b)?;
                    let mut r = Val::zero(x.n);
                    for i in 0..x.n as usize {
                        r.l[i] = value::binary(*op, ok, x.l[i], y.l[i]);
                    }
                    r
                }
                ExprKind::Convert(v) => {
                    let from = kind_of(&f.expr(*v).ty);
                    let mut x = self.expr(fr, *v)?;
                    for l in &mut x.l[..x.n as usize] {
                        *l = value::convert(*l, from, k);
                    }
                    x
                }
                ExprKind::Select(c, a, b) => {
                    let cv = self.expr(fr, *c)?;
                    let x = self.expr(fr, *a)?;
                    let y = self.expr(fr, *b)?;
                    let mut r = Val::zero(n);
                    for i in 0..n as usize {
                        let ci = if cv.n == 1 { 0 } else { i };
                        r.l[i] = if cv.l[ci] & 1 != 0 { x.l[i] } else { y.l[i] };
                    }
                    r
                }
                ExprKind::Math(m, args) => self.math(fr, *m, args, ty)?,
                ExprKind::SystemValue(sv) => {
                    let info = sv.info();
                    if let Some((offset, stages)) = dxr_abi::ctx_system_value(*sv) {
                        let stage = (*self.ctx).stage;
                        if (1u32 << stage) & stages.0 as u32 == 0 {
                            let mut out = [0u32; 4];
                            Self::status((self.host().sysval)(
                                self.ctx,
                                *sv as u32,
                                out.as_mut_ptr(),
                            ))?;
                            return self.load_value(ty, out.as_ptr() as *const u8);
                        }
                        return self.load_value(ty, (self.ctx as *const u8).add(offset as usize));
                    }
                    let mut out = [0u32; 32];
                    Self::status((self.host().sysval)(self.ctx, *sv as u32, out.as_mut_ptr()))?;
                    match info.returns {
                        ValueType::Bool => Val::scalar((out[0] != 0) as u64),
                        _ => self.load_value(ty, out.as_ptr() as *const u8)?,
                    }
                }
                ExprKind::MatrixResize(a) => {
                    let Some((_, sc)) = f.expr(*a).ty.matrix_dims() else {
                        return invariant();
                    };
                    let Some((r, c)) = ty.matrix_dims() else {
                        return invariant();
                    };
                    let m = self.expr(fr, *a)?;
                    let mut out = Val::zero(r * c);
                    for i in 0..r as usize {
                        for j in 0..c as usize {
                            out.l[i * c as usize + j] = m.l[i * sc as usize + j];
                        }
                    }
                    out
                }
                ExprKind::ResourceSlot(g) => {
                    let ir::GlobalKind::Resource { slot, .. } = self.m.global(*g).kind else {
                        return invariant();
                    };
                    Val::scalar(self.slot_value(fr, slot).wrapping_add(1) as u64)
                }
                ExprKind::ResourceInfo(g, what) => {
                    let ir::GlobalKind::Resource { slot, .. } = self.m.global(*g).kind else {
                        return invariant();
                    };
                    let d = &*self.resource_desc(fr, slot);
                    Val::scalar(match what {
                        ir::ResourceInfo::Width => d.width,
                        ir::ResourceInfo::Height => d.height,
                        ir::ResourceInfo::Depth => d.depth,
                        ir::ResourceInfo::Cubes => d.depth / 6,
                        ir::ResourceInfo::Stride => d.stride,
                        ir::ResourceInfo::Bytes => d.len as u32,
                    } as u64)
                }
                ExprKind::RawLoad(g, addr) => {
                    let a = self.expr(fr, *addr)?.l[0] as u32;
                    let (ptr, ok) = self.raw_address(fr, *g, a, self.m.size_of(ty))?;
                    if ok {
                        self.load_value(ty, ptr)?
                    } else {
                        Val::zero(n)
                    }
                }
                ExprKind::Gather {
                    texture,
                    sampler,
                    uv,
                    channel,
                    compare,
                } => {
                    let (ts, ss) = self.texture_sampler_slots(*texture, *sampler)?;
                    let uvv = self.expr(fr, *uv)?;
                    let (tsv, ssv) = (self.slot_value(fr, ts), self.slot_value(fr, ss));
                    let mut out = [0u32; 4];
                    let (u, v) = (uvv.f(0), uvv.f(1));
                    match compare {
                        Some(r) => {
                            let r = ff(self.expr(fr, *r)?.l[0]);
                            Self::status((self.host().gather_cmp)(
                                self.ctx,
                                tsv,
                                ssv,
                                u,
                                v,
                                *channel as u32,
                                r,
                                out.as_mut_ptr(),
                            ))?;
                        }
                        None => Self::status((self.host().gather)(
                            self.ctx,
                            tsv,
                            ssv,
                            u,
                            v,
                            *channel as u32,
                            out.as_mut_ptr(),
                        ))?,
                    }
                    self.load_value(ty, out.as_ptr() as *const u8)?
                }
                ExprKind::SampleCmp {
                    texture,
                    sampler,
                    uv,
                    compare,
                } => {
                    let (ts, ss) = self.texture_sampler_slots(*texture, *sampler)?;
                    let uvv = self.expr(fr, *uv)?;
                    let (tsv, ssv) = (self.slot_value(fr, ts), self.slot_value(fr, ss));
                    let r = ff(self.expr(fr, *compare)?.l[0]);
                    let mut out = [0f32; 4];
                    Self::status((self.host().sample_cmp)(
                        self.ctx,
                        tsv,
                        ssv,
                        uvv.f(0),
                        uvv.f(1),
                        r,
                        out.as_mut_ptr(),
                    ))?;
                    self.load_value(ty, out.as_ptr() as *const u8)?
                }
                ExprKind::Sample {
                    texture,
                    sampler,
                    uv,
                    lod,
                } => {
                    let (ts, ss) = self.texture_sampler_slots(*texture, *sampler)?;
                    let uvv = self.expr(fr, *uv)?;
                    let l = ff(self.expr(fr, *lod)?.l[0]);
                    let (tsv, ssv) = (self.slot_value(fr, ts), self.slot_value(fr, ss));
                    let mut out = [0f32; 4];
                    if let ir::GlobalKind::Resource {
                        ty: ir::ResourceType::Texture(shape, ..),
                        ..
                    } = self.m.global(*texture).kind
                    {
                        let coords = [uvv.f(0), uvv.f(1), uvv.f(2), uvv.f(3)];
                        Self::status((self.host().sample_layers)(
                            self.ctx,
                            tsv,
                            ssv,
                            shape as u32,
                            coords.as_ptr(),
                            l,
                            out.as_mut_ptr(),
                        ))?;
                    } else {
                        Self::status((self.host().sample)(
                            self.ctx,
                            tsv,
                            ssv,
                            uvv.f(0),
                            uvv.f(1),
                            l,
                            out.as_mut_ptr(),
                        ))?;
                    }
                    self.load_value(ty, out.as_ptr() as *const u8)?
                }
                ExprKind::TextureLoad(g, coord) => {
                    let c = self.expr(fr, *coord)?;
                    let (addr, inb, _) = self.texel(fr, *g, &c)?;
                    if inb {
                        self.load_value(ty, addr)?
                    } else {
                        Val::zero(n)
                    }
                }
            })
        }
    }

    unsafe fn math(
        &mut self,
        fr: &mut Frame<'p>,
        m: MathFn,
        args: &'p [ir::ExprId],
        rty: &Type,
    ) -> R<Val> {
        use dxr_abi::MathOp as O;
        use MathFn as M;
        let f = fr.f;
        let Some(&a0) = args.first() else {
            return invariant();
        };
        let at = f.expr(a0).ty.clone();
        let mut v = Vec::new();
        for a in args {
            v.push(unsafe { self.expr(fr, *a)? });
        }
        let k = kind_of(&at);
        let n = lanes_of(&at) as usize;
        let rn = lanes_of(rty);
        let map = |x: &Val, f: &mut dyn FnMut(u64) -> u64| -> Val {
            let mut r = Val::zero(x.n);
            for i in 0..x.n as usize {
                r.l[i] = f(x.l[i]);
            }
            r
        };
        let map2 = |x: &Val, y: &Val, f: &mut dyn FnMut(u64, u64) -> u64| -> Val {
            let mut r = Val::zero(x.n);
            for i in 0..x.n as usize {
                r.l[i] = f(x.l[i], y.l[i]);
            }
            r
        };
        let fl = |x: f32| fb(x);
        // Lane arithmetic of kind `k`.
        let add = |a: u64, b: u64| value::binary(ir::BinaryOp::Add, k, a, b);
        let sub = |a: u64, b: u64| value::binary(ir::BinaryOp::Sub, k, a, b);
        let mul = |a: u64, b: u64| value::binary(ir::BinaryOp::Mul, k, a, b);
        let div = |a: u64, b: u64| value::binary(ir::BinaryOp::Div, k, a, b);
        let dot = |x: &Val, y: &Val| -> u64 {
            let mut acc = mul(x.l[0], y.l[0]);
            for i in 1..x.n as usize {
                acc = add(acc, mul(x.l[i], y.l[i]));
            }
            acc
        };
        let sqrt = |x: u64| match k {
            ScalarKind::Double => db(dd(x).sqrt()),
            _ => fl(ff(x).sqrt()),
        };
        let one = match k {
            ScalarKind::Double => db(1.0),
            _ => fb(1.0),
        };
        let floor = |x: u64| match k {
            ScalarKind::Double => db(dd(x).floor()),
            _ => fl(ff(x).floor()),
        };
        Ok(match m {
            M::Mul => return unsafe { self.mul(fr, args, &v, rty) },
            M::Transpose => {
                let Some((r, c)) = rty.matrix_dims() else {
                    return invariant();
                };
                let (r, c) = (r as usize, c as usize);
                let mut out = Val::zero((r * c) as u8);
                for i in 0..r {
                    for j in 0..c {
                        out.l[i * c + j] = v[0].l[j * r + i];
                    }
                }
                out
            }
            M::Determinant => {
                let Some((dn, _)) = at.matrix_dims() else {
                    return invariant();
                };
                let e: Vec<f32> = v[0].lanes().iter().map(|x| ff(*x)).collect();
                Val::scalar(fb(determinant(&e, dn as usize)))
            }
            M::Faceforward => {
                let d = ff(dot(&v[1], &v[2]));
                let neg = d < 0.0;
                map(&v[0], &mut |x| if neg { x } else { fb(-ff(x)) })
            }
            M::Ldexp => {
                let e = map(&v[1], &mut |x| fb(self.math1(O::Exp2, ff(x))));
                map2(&v[0], &e, &mut |a, b| fb(ff(a) * ff(b)))
            }
            M::Frexp | M::FrexpExponent => map(&v[0], &mut |x| {
                let u = x as u32;
                let e8 = (u >> 23) & 0xFF;
                if m == M::FrexpExponent {
                    let e = if e8 == 0 { 0 } else { e8 as i32 - 126 };
                    fb(e as f32)
                } else if e8 == 0 {
                    0
                } else {
                    ((u & 0x807F_FFFF) | 0x3F00_0000) as u64
                }
            }),
            M::Dot => Val::scalar(dot(&v[0], &v[1])),
            M::Length => Val::scalar(sqrt(dot(&v[0], &v[0]))),
            M::Distance => {
                let d = map2(&v[0], &v[1], &mut |a, b| sub(a, b));
                Val::scalar(sqrt(dot(&d, &d)))
            }
            M::Normalize => {
                let r = div(one, sqrt(dot(&v[0], &v[0])));
                map(&v[0], &mut |x| mul(x, r))
            }
            M::Reflect => {
                let d2 = fb(2.0 * ff(dot(&v[0], &v[1])));
                map2(&v[0], &v[1], &mut |i, nn| fb(ff(i) - ff(d2) * ff(nn)))
            }
            M::Refract => {
                let (i, nn, eta) = (&v[0], &v[1], ff(v[2].l[0]));
                let d = ff(dot(i, nn));
                let kk = 1.0 - (eta * eta) * (1.0 - d * d);
                let c = eta * d + kk.sqrt();
                if kk >= 0.0 {
                    map2(i, nn, &mut |a, b| fb(eta * ff(a) - c * ff(b)))
                } else {
                    Val::zero(i.n)
                }
            }
            M::Cross => {
                let (a, b) = (&v[0], &v[1]);
                let mut c = Val::zero(3);
                for (o, (i, j)) in [(1, 2), (2, 0), (0, 1)].into_iter().enumerate() {
                    c.l[o] = fb(a.f(i) * b.f(j) - a.f(j) * b.f(i));
                }
                c
            }
            M::Sqrt => map(&v[0], &mut |x| sqrt(x)),
            M::Rsqrt => map(&v[0], &mut |x| div(one, sqrt(x))),
            M::Rcp => map(&v[0], &mut |x| div(one, x)),
            M::Floor => map(&v[0], &mut |x| floor(x)),
            M::Ceil => map(&v[0], &mut |x| match k {
                ScalarKind::Double => db(dd(x).ceil()),
                _ => fl(ff(x).ceil()),
            }),
            M::Trunc => map(&v[0], &mut |x| match k {
                ScalarKind::Double => db(dd(x).trunc()),
                _ => fl(ff(x).trunc()),
            }),
            M::Round => map(&v[0], &mut |x| match k {
                ScalarKind::Double => db(dd(x).round_ties_even()),
                _ => fl(ff(x).round_ties_even()),
            }),
            M::Frac => map(&v[0], &mut |x| sub(x, floor(x))),
            M::Abs => map(&v[0], &mut |x| match k {
                ScalarKind::Float => x & 0x7FFF_FFFF,
                ScalarKind::Double => x & !(1u64 << 63),
                ScalarKind::Int => (x as u32 as i32).wrapping_abs() as u32 as u64,
                ScalarKind::Int64 => (x as i64).wrapping_abs() as u64,
                _ => x,
            }),
            M::Min | M::Max => {
                let max = m == M::Max;
                map2(&v[0], &v[1], &mut |a, b| value::min_max(k, a, b, max))
            }
            M::Clamp => {
                let lo = map2(&v[0], &v[1], &mut |a, b| value::min_max(k, a, b, true));
                map2(&lo, &v[2], &mut |a, b| value::min_max(k, a, b, false))
            }
            M::Saturate => map(&v[0], &mut |x| {
                let lo = value::min_max(k, x, fb(0.0), true);
                value::min_max(k, lo, fb(1.0), false)
            }),
            M::Lerp => {
                let mut r = Val::zero(n as u8);
                for i in 0..n {
                    r.l[i] = add(v[0].l[i], mul(v[2].l[i], sub(v[1].l[i], v[0].l[i])));
                }
                r
            }
            M::Mad => {
                let mut r = Val::zero(n as u8);
                for i in 0..n {
                    r.l[i] = add(mul(v[0].l[i], v[1].l[i]), v[2].l[i]);
                }
                r
            }
            M::Fma => {
                let mut r = Val::zero(n as u8);
                for i in 0..n {
                    r.l[i] = match k {
                        ScalarKind::Double => {
                            db(dd(v[0].l[i]).mul_add(dd(v[1].l[i]), dd(v[2].l[i])))
                        }
                        _ => fb(ff(v[0].l[i]).mul_add(ff(v[1].l[i]), ff(v[2].l[i]))),
                    };
                }
                r
            }
            M::Fmod => map2(&v[0], &v[1], &mut |a, b| {
                // q = x/y; f = frac(|q|), negated when q < 0; f·y (DXC's lowering).
                let q = ff(a) / ff(b);
                let aq = q.abs();
                let fr = aq - aq.floor();
                let fr = if q < 0.0 { -fr } else { fr };
                fb(fr * ff(b))
            }),
            M::Step => map2(&v[0], &v[1], &mut |y, x| {
                fb(if ff(x) < ff(y) { 0.0 } else { 1.0 })
            }),
            M::Smoothstep => {
                let mut r = Val::zero(n as u8);
                for i in 0..n {
                    let (a, b, x) = (ff(v[0].l[i]), ff(v[1].l[i]), ff(v[2].l[i]));
                    let q = (x - a) / (b - a);
                    let t = value::min_max_f32(value::min_max_f32(q, 0.0, true), 1.0, false);
                    r.l[i] = fb((t * t) * (3.0 - 2.0 * t));
                }
                r
            }
            M::Degrees => map(&v[0], &mut |x| fb(ff(x) * (180.0 / std::f32::consts::PI))),
            M::Radians => map(&v[0], &mut |x| fb(ff(x) * (std::f32::consts::PI / 180.0))),
            M::Sin
            | M::Cos
            | M::Tan
            | M::Asin
            | M::Acos
            | M::Atan
            | M::Sinh
            | M::Cosh
            | M::Tanh
            | M::Exp2
            | M::Log2 => {
                let op = match m {
                    M::Sin => O::Sin,
                    M::Cos => O::Cos,
                    M::Tan => O::Tan,
                    M::Asin => O::Asin,
                    M::Acos => O::Acos,
                    M::Atan => O::Atan,
                    M::Sinh => O::Sinh,
                    M::Cosh => O::Cosh,
                    M::Tanh => O::Tanh,
                    M::Exp2 => O::Exp2,
                    _ => O::Log2,
                };
                map(&v[0], &mut |x| fb(self.math1(op, ff(x))))
            }
            M::Exp | M::Log | M::Log10 if self.p.precise => {
                let op = match m {
                    M::Exp => O::Exp,
                    M::Log => O::Log,
                    _ => O::Log10,
                };
                map(&v[0], &mut |x| fb(self.math1(op, ff(x))))
            }
            M::Exp => map(&v[0], &mut |x| {
                fb(self.math1(O::Exp2, ff(x) * std::f32::consts::LOG2_E))
            }),
            M::Log | M::Log10 => {
                let c = if m == M::Log {
                    std::f32::consts::LN_2
                } else {
                    std::f32::consts::LN_2 / std::f32::consts::LN_10
                };
                map(&v[0], &mut |x| fb(self.math1(O::Log2, ff(x)) * c))
            }
            M::Pow => {
                let two = matches!(f.expr(args[1]).kind, ExprKind::Literal(ir::Literal::Float(x)) if x == 2.0);
                if two {
                    // A constant exponent of 2 is x·x (DXC), so pow(−2, 2) = 4.
                    map(&v[0], &mut |x| fb(ff(x) * ff(x)))
                } else if self.p.precise {
                    map2(&v[0], &v[1], &mut |x, y| {
                        fb(self.math2(O::Pow, ff(x), ff(y)))
                    })
                } else {
                    map2(&v[0], &v[1], &mut |x, y| {
                        let l = self.math1(O::Log2, ff(x));
                        fb(self.math1(O::Exp2, ff(y) * l))
                    })
                }
            }
            M::Atan2 => map2(&v[0], &v[1], &mut |y, x| {
                fb(self.math2(O::Atan2, ff(y), ff(x)))
            }),
            M::Sign => map(&v[0], &mut |x| {
                let (gt, lt) = match k {
                    ScalarKind::Float => (ff(x) > 0.0, ff(x) < 0.0),
                    ScalarKind::Double => (dd(x) > 0.0, dd(x) < 0.0),
                    ScalarKind::Int => ((x as u32 as i32) > 0, (x as u32 as i32) < 0),
                    ScalarKind::Int64 => ((x as i64) > 0, (x as i64) < 0),
                    _ => (x != 0, false),
                };
                (gt as i32 - lt as i32) as u32 as u64
            }),
            M::IsNan | M::IsInf | M::IsFinite => map(&v[0], &mut |x| {
                let x = if k == ScalarKind::Double {
                    dd(x)
                } else {
                    ff(x) as f64
                };
                (match m {
                    M::IsNan => x.is_nan(),
                    M::IsInf => x.abs() == f64::INFINITY,
                    _ => x.abs() < f64::INFINITY,
                }) as u64
            }),
            M::Any | M::All => {
                let bools = v[0]
                    .lanes()
                    .iter()
                    .map(|x| value::convert(*x, k, ScalarKind::Bool));
                let r = if m == M::Any {
                    bools.fold(0, |a, b| a | b)
                } else {
                    bools.fold(1, |a, b| a & b)
                };
                Val::scalar(if n == 0 { 0 } else { r })
            }
            M::Countbits => map(&v[0], &mut |x| x.count_ones() as u64),
            M::Reversebits => map(&v[0], &mut |x| {
                if k.is_64bit() {
                    x.reverse_bits()
                } else {
                    (x as u32).reverse_bits() as u64
                }
            }),
            M::Firstbitlow => map(&v[0], &mut |x| {
                if x == 0 {
                    u32::MAX as u64
                } else {
                    x.trailing_zeros() as u64
                }
            }),
            M::Firstbithigh => map(&v[0], &mut |x| {
                let w = k.size() * 8;
                let neg = k.is_signed() && (x >> (w - 1)) & 1 != 0;
                let x = if neg {
                    !x & if w == 64 { u64::MAX } else { 0xFFFF_FFFF }
                } else {
                    x
                };
                if x == 0 {
                    u32::MAX as u64
                } else {
                    (63 - x.leading_zeros()) as u64
                }
            }),
            M::Asuint | M::Asint | M::Asfloat => {
                let mut r = v[0];
                r.n = rn;
                r
            }
            M::F32tof16 => map(&v[0], &mut |x| {
                self.math1(O::F32ToF16, ff(x)).to_bits() as u64
            }),
            M::F16tof32 => map(&v[0], &mut |x| fb(self.math1(O::F16ToF32, ff(x)))),
        })
    }

    /// `mul`: dot products, matrix × vector, vector × matrix, matrix × matrix.
    unsafe fn mul(
        &mut self,
        fr: &mut Frame<'p>,
        args: &'p [ir::ExprId],
        v: &[Val],
        rty: &Type,
    ) -> R<Val> {
        let ta = fr.f.expr(args[0]).ty.clone();
        let tb = fr.f.expr(args[1]).ty.clone();
        let k = kind_of(rty);
        let add = |a: u64, b: u64| value::binary(ir::BinaryOp::Add, k, a, b);
        let mul = |a: u64, b: u64| value::binary(ir::BinaryOp::Mul, k, a, b);
        let (a, b) = (&v[0], &v[1]);
        Ok(match (&ta, &tb) {
            (Type::Matrix(_, r, inner), Type::Matrix(_, _, c)) => {
                let (r, inner, c) = (*r as usize, *inner as usize, *c as usize);
                let mut out = Val::zero((r * c) as u8);
                for i in 0..r {
                    for j in 0..c {
                        let mut acc = mul(a.l[i * inner], b.l[j]);
                        for kk in 1..inner {
                            acc = add(acc, mul(a.l[i * inner + kk], b.l[kk * c + j]));
                        }
                        out.l[i * c + j] = acc;
                    }
                }
                out
            }
            (Type::Vector(..), Type::Vector(..)) => {
                let mut acc = mul(a.l[0], b.l[0]);
                for i in 1..a.n as usize {
                    acc = add(acc, mul(a.l[i], b.l[i]));
                }
                Val::scalar(acc)
            }
            (Type::Matrix(_, r, c), _) => {
                // M × v: one dot product per row.
                let (r, c) = (*r as usize, *c as usize);
                let mut out = Val::zero(r as u8);
                for i in 0..r {
                    let mut acc = mul(a.l[i * c], b.l[0]);
                    for j in 1..c {
                        acc = add(acc, mul(a.l[i * c + j], b.l[j]));
                    }
                    out.l[i] = acc;
                }
                out
            }
            (_, Type::Matrix(_, r, c)) => {
                // v × M: Σ_i v[i]·M[i], row by row in order.
                let (r, c) = (*r as usize, *c as usize);
                let mut out = Val::zero(c as u8);
                for j in 0..c {
                    let mut acc = mul(a.l[0], b.l[j]);
                    for i in 1..r {
                        acc = add(acc, mul(a.l[i], b.l[i * c + j]));
                    }
                    out.l[j] = acc;
                }
                out
            }
            _ => return invariant(),
        })
    }
}

/// Byte offsets of a value's lanes in memory: those of a component selection or all of them,
/// `k.size()` apart, or a layout's stride apart for a row of a column-major matrix.
fn lane_offsets(ty: &Type, comps: Option<&[u8]>, layout: Layout) -> Vec<usize> {
    let step = match layout {
        Layout::Strided(st) => st,
        _ => kind_of(ty).size() as usize,
    };
    match comps {
        Some(c) => c.iter().map(|i| *i as usize * step).collect(),
        None => (0..lanes_of(ty) as usize).map(|i| i * step).collect(),
    }
}

/// Byte offset of element (i, j) of an r×c matrix of `w`-byte scalars: row by row, or column
/// by column in buffer memory.
fn matrix_offset(layout: Layout, i: usize, j: usize, r: usize, c: usize, w: usize) -> usize {
    if layout == Layout::Columns {
        (j * r + i) * w
    } else {
        (i * c + j) * w
    }
}

/// Picks components (a scalar repeats).
fn swizzle(v: &Val, t: &Type, pat: &[u8]) -> Val {
    let scalar = t.components() == Some(1);
    let lanes: Vec<u64> = pat
        .iter()
        .map(|i| if scalar { v.l[0] } else { v.l[*i as usize] })
        .collect();
    Val::from_lanes(&lanes)
}

/// The determinant of a row-major n×n matrix by Laplace expansion along the first row.
fn determinant(m: &[f32], n: usize) -> f32 {
    if n == 1 {
        return m[0];
    }
    if n == 2 {
        return m[0] * m[3] - m[1] * m[2];
    }
    let mut acc: Option<f32> = None;
    for j in 0..n {
        let minor: Vec<f32> = (1..n)
            .flat_map(|r| (0..n).filter(move |c| *c != j).map(move |c| r * n + c))
            .map(|i| m[i])
            .collect();
        let t = m[j] * determinant(&minor, n - 1);
        acc = Some(match acc {
            None => t,
            Some(a) if j % 2 == 1 => a - t,
            Some(a) => a + t,
        });
    }
    acc.unwrap_or(m[0])
}
