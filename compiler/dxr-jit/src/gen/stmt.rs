//! Statements, and calls of user functions.

use super::*;

impl Gen<'_, '_> {
    pub(super) fn stmt(&mut self, s: &ir::Stmt) -> R<()> {
        match s {
            ir::Stmt::Store(p, v) => {
                let v = self.expr(*v)?;
                self.write(p, v)
            }
            ir::Stmt::Copy(d, s) if self.cbuffer_field(s).is_some() => {
                // From constant-buffer packing into private (C-like) layout.
                let Some((row_major, ty)) = self.cbuffer_field(s) else {
                    return invariant("constant-buffer copy");
                };
                let (sa, so, _, _) = self.address(s)?;
                let (da, doff, dv, _) = self.address(d)?;
                self.guarded(dv, |g| g.cbuffer_copy(&ty, sa, so, da, doff, row_major))
            }
            ir::Stmt::Copy(d, s) => {
                let (sa, so, sv, ty) = self.address(s)?;
                let (da, doff, dv, _) = self.address(d)?;
                let size = self.m.size_of(&ty);
                let valid = match (sv, dv) {
                    (Some(a), Some(b)) => Some(self.b.ins().band(a, b)),
                    (a, b) => a.or(b),
                };
                let (sb, db) = (self.in_buffer(s), self.in_buffer(d));
                // An element past the end of the source reads as zeros: the destination is
                // zeroed first (then overwritten when the source is in range).
                if sv.is_some() {
                    self.guarded(dv, |g| {
                        g.zero_bytes(da, doff, size);
                        Ok(())
                    })?;
                }
                self.guarded(valid, |g| {
                    if (sb || db) && g.has_matrix(&ty) {
                        // Matrices inside change between buffer and private layout.
                        g.copy_typed(da, doff, db, sa, so, sb, &ty, false);
                    } else {
                        g.copy_bytes(da, doff, sa, so, size);
                    }
                    Ok(())
                })
            }
            ir::Stmt::Zero(p) => {
                let (loc, ty) = self.place(p)?;
                match loc {
                    Loc::Var(var, vt, None) => {
                        let z = self.zero(&vt)?;
                        self.b.def_var(var, z);
                        Ok(())
                    }
                    Loc::Mem {
                        addr,
                        offset,
                        valid,
                        comps: None,
                        ..
                    } => {
                        let size = self.m.size_of(&ty);
                        self.guarded(valid, |g| {
                            g.zero_bytes(addr, offset, size);
                            Ok(())
                        })
                    }
                    _ => {
                        let z = self.zero(&ty)?;
                        self.write(p, z)
                    }
                }
            }
            ir::Stmt::If(c, t, e) => {
                let c = self.expr(*c)?;
                let then = self.b.create_block();
                let els = self.b.create_block();
                let done = self.b.create_block();
                self.b.ins().brif(c, then, &[], els, &[]);
                self.b.switch_to_block(then);
                self.block(t)?;
                if !self.terminated() {
                    self.b.ins().jump(done, &[]);
                }
                self.b.switch_to_block(els);
                self.block(e)?;
                if !self.terminated() {
                    self.b.ins().jump(done, &[]);
                }
                self.b.switch_to_block(done);
                Ok(())
            }
            ir::Stmt::Loop(body, cont) => {
                let site = self.span;
                // A loop that reaches a wave intrinsic counts its iterations: lanes meet only
                // in the same iteration (the same dynamic instance of the intrinsic).
                let counter = (self.reaches_wave(body) || self.reaches_wave(cont)).then(|| {
                    let v = self.b.declare_var(types::I32);
                    let z = self.iconst(0);
                    self.b.def_var(v, z);
                    v
                });
                let head = self.b.create_block();
                let cblock = self.b.create_block();
                let exit = self.b.create_block();
                self.b.ins().jump(head, &[]);
                self.b.switch_to_block(head);
                self.loop_tick(site)?;
                if let Some(v) = counter {
                    let n = self.b.use_var(v);
                    let n = self.b.ins().iadd_imm_s(n, 1);
                    self.b.def_var(v, n);
                    self.wave_loops.push((site, v));
                }
                self.loops.push((cblock, exit));
                self.block(body)?;
                if !self.terminated() {
                    self.b.ins().jump(cblock, &[]);
                }
                self.b.switch_to_block(cblock);
                self.block(cont)?;
                if !self.terminated() {
                    self.b.ins().jump(head, &[]);
                }
                self.loops.pop();
                if counter.is_some() {
                    self.wave_loops.pop();
                }
                self.b.switch_to_block(exit);
                Ok(())
            }
            ir::Stmt::Break | ir::Stmt::Continue => {
                let Some((c, e)) = self.loops.last().copied() else {
                    return invariant("break outside a loop");
                };
                let target = if matches!(s, ir::Stmt::Break) { e } else { c };
                self.b.ins().jump(target, &[]);
                Ok(())
            }
            ir::Stmt::Return(v) => {
                if let Some(v) = v {
                    let ty = self.f.expr(*v).ty.clone();
                    let val = self.expr(*v)?;
                    let Some(rp) = self.ret_ptr else {
                        return invariant("return value without a return slot");
                    };
                    self.store_value(&ty, val, rp, 0)?;
                }
                self.store_budget();
                let z = self.iconst(0);
                self.b.ins().return_(&[z]);
                Ok(())
            }
            ir::Stmt::BindResource {
                alias,
                first,
                count,
                index,
            } => self.bind_resource(*alias, *first, *count, *index),
            ir::Stmt::ReturnAggregate(p) => {
                let Some(rp) = self.ret_ptr else {
                    return invariant("aggregate return without a return slot");
                };
                let (sa, so, sv, ty) = self.address(p)?;
                let size = self.m.size_of(&ty);
                if sv.is_some() {
                    self.zero_bytes(rp, 0, size);
                }
                self.guarded(sv, |g| {
                    g.copy_bytes(rp, 0, sa, so, size);
                    Ok(())
                })?;
                self.store_budget();
                let z = self.iconst(0);
                self.b.ins().return_(&[z]);
                Ok(())
            }
            ir::Stmt::Call(fid, args, result) => self.call(*fid, args, *result),
            ir::Stmt::TraceRay(t) => self.trace_ray(t),
            // Both end the shader: the host returns a status that every caller passes up.
            ir::Stmt::Barrier { sync, device } => {
                let mode = self.iconst(
                    (*sync as i64 * dxr_abi::barrier::SYNC as i64)
                        | (*device as i64 * dxr_abi::barrier::DEVICE as i64),
                );
                self.host_call(HostFn::Barrier, &[mode])
            }
            ir::Stmt::CounterAdd { buffer, delta, old } => {
                let ir::GlobalKind::Resource { slot, .. } = self.m.global(*buffer).kind else {
                    return invariant("a counter on a non-resource");
                };
                let s = self.slot(4);
                let out = self.b.ins().stack_addr(PTR, s, 0);
                let sv = self.slot_value(slot);
                let d = self.iconst(*delta as i64);
                self.host_call(HostFn::CounterAdd, &[sv, d, out])?;
                let v = self.b.ins().load(types::I32, flags(), out, 0);
                let p = ir::Place::root(ir::PlaceRoot::Local(*old));
                self.write(&p, v)
            }
            ir::Stmt::Printf { format, args } => {
                // One 64-bit word a lane, in a stack buffer.
                let s = self.slot((args.len() * 8) as u32);
                let buf = self.b.ins().stack_addr(PTR, s, 0);
                for (i, a) in args.iter().enumerate() {
                    let v = self.expr(*a)?;
                    self.b.ins().store(flags(), v, buf, (i * 8) as i32);
                }
                let (Some(&gv), Some(text)) = (
                    self.strings.get(*format as usize),
                    self.m.strings.get(*format as usize),
                ) else {
                    return invariant("printf format string missing");
                };
                let fmt = self.b.ins().symbol_value(PTR, gv);
                let len = self.iconst(text.len() as i64);
                let count = self.iconst(args.len() as i64);
                self.host_call(HostFn::Printf, &[fmt, len, buf, count])
            }
            ir::Stmt::IgnoreHit => self.host_call(HostFn::IgnoreHit, &[]),
            ir::Stmt::AcceptHitAndEndSearch => self.host_call(HostFn::AcceptHitAndEndSearch, &[]),
            ir::Stmt::ReportHit {
                t,
                kind,
                attributes,
                attr_type,
                result,
            } => {
                let tv = self.expr(*t)?;
                let kv = self.expr(*kind)?;
                let (a, o, _, _) = self.address(attributes)?;
                let ptr = self.b.ins().iadd_imm_s(a, o as i64);
                let size = self.iconst(self.m.size_of(&Type::Struct(*attr_type)) as i64);
                let s = self.slot(4);
                let out = self.b.ins().stack_addr(PTR, s, 0);
                self.host_call(HostFn::ReportHit, &[tv, kv, ptr, size, out])?;
                let r = self.load_scalar(ScalarKind::Bool, out, 0);
                self.write(&ir::Place::root(ir::PlaceRoot::Local(*result)), r)
            }
            ir::Stmt::Wave {
                op,
                value,
                extra,
                result,
            } => self.wave(*op, *value, *extra, *result),
            ir::Stmt::CallShader {
                index,
                param,
                param_type,
            } => {
                let iv = self.expr(*index)?;
                let (a, o, _, _) = self.address(param)?;
                let ptr = self.b.ins().iadd_imm_s(a, o as i64);
                let size = self.iconst(self.m.size_of(&Type::Struct(*param_type)) as i64);
                let id = self.iconst(self.m.layout_id(*param_type) as i64);
                self.host_call(HostFn::CallShader, &[iv, ptr, size, id])
            }
            ir::Stmt::RayQuery {
                handle,
                op,
                args,
                accel,
                ray,
                result,
            } => self.ray_query(*handle, *op, args, *accel, ray.as_ref(), *result),
            ir::Stmt::HitObject(h) => self.hit_object(h),
            ir::Stmt::RawStore(g, addr, value) => {
                let vt = self.f.expr(*value).ty.clone();
                let a = self.expr(*addr)?;
                let v = self.expr(*value)?;
                let (ptr, ok) = self.raw_address(*g, a, self.m.size_of(&vt))?;
                self.guarded(Some(ok), |g| g.store_value(&vt, v, ptr, 0))
            }
            ir::Stmt::Atomic(op, place, value, old) => {
                let v = self.expr(*value)?;
                let (loc, ty) = self.place(place)?;
                let Loc::Mem {
                    addr,
                    offset,
                    valid,
                    comps: None,
                    ..
                } = loc
                else {
                    return invariant("atomic on a non-memory place");
                };
                let signed = ty.scalar_kind() == Some(ScalarKind::Int);
                use cranelift_codegen::ir::AtomicRmwOp as A;
                let rmw = match op {
                    ir::AtomicOp::Add => A::Add,
                    ir::AtomicOp::Min if signed => A::Smin,
                    ir::AtomicOp::Min => A::Umin,
                    ir::AtomicOp::Max if signed => A::Smax,
                    ir::AtomicOp::Max => A::Umax,
                    ir::AtomicOp::And => A::And,
                    ir::AtomicOp::Or => A::Or,
                    ir::AtomicOp::Xor => A::Xor,
                    ir::AtomicOp::Exchange => A::Xchg,
                };
                // Out-of-range atomics do nothing and return 0.
                let s = self.slot(4);
                let old_addr = self.b.ins().stack_addr(PTR, s, 0);
                let zero = self.iconst(0);
                self.b.ins().store(flags(), zero, old_addr, 0);
                self.guarded(valid, |g| {
                    let p = g.b.ins().iadd_imm_s(addr, offset as i64);
                    let r = g.b.ins().atomic_rmw(types::I32, flags(), rmw, p, v);
                    g.b.ins().store(flags(), r, old_addr, 0);
                    Ok(())
                })?;
                if let Some(o) = old {
                    let r = self.b.ins().load(types::I32, flags(), old_addr, 0);
                    self.write(o, r)?;
                }
                Ok(())
            }
            ir::Stmt::AtomicCompareExchange(place, compare, value, old) => {
                let c = self.expr(*compare)?;
                let v = self.expr(*value)?;
                let (loc, _) = self.place(place)?;
                let Loc::Mem {
                    addr,
                    offset,
                    valid,
                    comps: None,
                    ..
                } = loc
                else {
                    return invariant("compare-exchange on a non-memory place");
                };
                // Out of range: nothing happens and the original reads as 0.
                let s = self.slot(4);
                let old_addr = self.b.ins().stack_addr(PTR, s, 0);
                let zero = self.iconst(0);
                self.b.ins().store(flags(), zero, old_addr, 0);
                self.guarded(valid, |g| {
                    let p = g.b.ins().iadd_imm_s(addr, offset as i64);
                    let r = g.b.ins().atomic_cas(flags(), p, c, v);
                    g.b.ins().store(flags(), r, old_addr, 0);
                    Ok(())
                })?;
                if let Some(o) = old {
                    let r = self.b.ins().load(types::I32, flags(), old_addr, 0);
                    self.write(o, r)?;
                }
                Ok(())
            }
            ir::Stmt::TextureStore(g, coord, value) => {
                if !matches!(
                    self.m.global(*g).kind,
                    ir::GlobalKind::Resource {
                        ty: ir::ResourceType::RwTexture2D(..)
                            | ir::ResourceType::Texture(_, _, _, true),
                        ..
                    }
                ) {
                    return invariant("texture store to a non-texture");
                }
                let c = self.expr(*coord)?;
                let v = self.expr(*value)?;
                let (addr, inb, vt) = self.texel(*g, c)?;
                self.guarded(Some(inb), |g| g.store_value(&vt, v, addr, 0))
            }
        }
    }

    pub(super) fn call(
        &mut self,
        fid: ir::FuncId,
        args: &[ir::Arg],
        result: Option<ir::LocalId>,
    ) -> R<()> {
        let callee = self.m.function(fid);
        let Some(fref) = self.funcs.get(&fid.0).copied() else {
            return invariant("call to an undeclared function");
        };
        let _ = self.callee_sigs.get(&fid.0);
        let mut vals = vec![self.ctx];
        let ret_slot = if callee.ret != Type::Void {
            let s = self.slot(self.m.size_of(&callee.ret));
            let a = self.b.ins().stack_addr(PTR, s, 0);
            vals.push(a);
            Some(s)
        } else {
            None
        };
        // Out and inout arguments go through temporaries and are copied back after the call,
        // in parameter order.
        let mut copy_back = Vec::new();
        for (p, a) in callee.params.iter().zip(args) {
            match a {
                ir::Arg::Value(e) => {
                    let v = self.expr(*e)?;
                    // Matrices go by pointer; the callee gets its own copy.
                    let v = if let Type::Matrix(..) = p.ty {
                        self.load_value(&p.ty, v, 0)?
                    } else {
                        v
                    };
                    vals.push(v);
                }
                ir::Arg::Aggregate(place) | ir::Arg::Ref(place) => {
                    let size = self.m.size_of(&p.ty);
                    let s = self.slot(size);
                    let tmp = self.b.ins().stack_addr(PTR, s, 0);
                    let copy_in =
                        matches!(a, ir::Arg::Aggregate(_)) || p.kind == ir::ParamKind::InOut;
                    if p.ty.is_value() {
                        if copy_in {
                            let v = self.read(place)?;
                            self.store_value(&p.ty, v, tmp, 0)?;
                        } else {
                            self.zero_bytes(tmp, 0, size);
                        }
                    } else if copy_in {
                        // An element past the end of an array reads as zeros.
                        let (sa, so, sv, _) = self.address(place)?;
                        if sv.is_some() {
                            self.zero_bytes(tmp, 0, size);
                        }
                        self.guarded(sv, |g| {
                            g.copy_bytes(tmp, 0, sa, so, size);
                            Ok(())
                        })?;
                    } else {
                        self.zero_bytes(tmp, 0, size);
                    }
                    if matches!(a, ir::Arg::Ref(_)) {
                        copy_back.push((place.clone(), p.ty.clone(), tmp));
                    }
                    vals.push(tmp);
                }
            }
        }
        // Lanes meet at a wave intrinsic only when they reached it through the same calls.
        let waves = self.wave_funcs.get(fid.0 as usize) == Some(&true);
        if waves {
            let (site, words) = self.wave_site();
            self.host_call(HostFn::WaveCall, &[site, words])?;
        }
        self.store_budget();
        let call = self.b.ins().call(fref, &vals);
        self.load_budget();
        let status = self.b.inst_results(call)[0];
        self.check_status(status);
        if waves {
            let null = self.b.ins().iconst(PTR, 0);
            let zero = self.iconst(0);
            self.host_call(HostFn::WaveCall, &[null, zero])?;
        }
        for (place, ty, tmp) in copy_back {
            if ty.is_value() {
                let v = self.load_value(&ty, tmp, 0)?;
                self.write(&place, v)?;
            } else {
                // Written back only to an element inside its array (out of range: dropped).
                let (da, doff, dv, _) = self.address(&place)?;
                let size = self.m.size_of(&ty);
                self.guarded(dv, |g| {
                    g.copy_bytes(da, doff, tmp, 0, size);
                    Ok(())
                })?;
            }
        }
        if let (Some(l), Some(s)) = (result, ret_slot) {
            let a = self.b.ins().stack_addr(PTR, s, 0);
            let ty = callee.ret.clone();
            let place = ir::Place::root(ir::PlaceRoot::Local(l));
            if ty.is_value() {
                let v = self.load_value(&ty, a, 0)?;
                self.write(&place, v)?;
            } else {
                let (da, doff, _, _) = self.address(&place)?;
                self.copy_bytes(da, doff, a, 0, self.m.size_of(&ty));
            }
        }
        Ok(())
    }

    /// A wave or quad intrinsic: the operands go to the host in a stack buffer, the result
    /// comes back in another.
    fn wave(
        &mut self,
        op: dxr_abi::Intrinsic,
        value: Option<ir::ExprId>,
        extra: Option<ir::ExprId>,
        result: ir::LocalId,
    ) -> R<()> {
        let s = self.slot((dxr_abi::WAVE_ARG_WORDS * 4) as u32);
        let args = self.b.ins().stack_addr(PTR, s, 0);
        let mut kind = dxr_abi::WaveKind {
            scalar: dxr_abi::ElemScalar::Uint,
            components: 0,
        };
        if let Some(e) = value {
            let ty = self.f.expr(e).ty.clone();
            let (Some(k), Some(n)) = (ty.scalar_kind(), ty.components()) else {
                return invariant("a wave operand that is not a scalar or vector");
            };
            kind = dxr_abi::WaveKind {
                scalar: k.elem(),
                components: n,
            };
            let v = self.expr(e)?;
            self.store_value(&ty, v, args, 0)?;
        }
        if let Some(e) = extra {
            let ty = self.f.expr(e).ty.clone();
            let v = self.expr(e)?;
            self.store_value(&ty, v, args, (dxr_abi::WAVE_EXTRA_WORD * 4) as i32)?;
        }
        let o = self.slot(32);
        let out = self.b.ins().stack_addr(PTR, o, 0);
        let opv = self.iconst(op as i64);
        let kv = self.iconst(kind.to_u32() as i64);
        let (site, words) = self.wave_site();
        self.host_call(HostFn::Wave, &[opv, kv, site, words, args, out])?;
        let ty = self.f.locals[result.0 as usize].ty.clone();
        let v = self.load_value(&ty, out, 0)?;
        self.write(&ir::Place::root(ir::PlaceRoot::Local(result)), v)
    }

    /// Where the statement being generated is, for lanes meeting at wave intrinsics: for each
    /// enclosing loop that reaches one, its (file, offset) and (`u32::MAX`, iteration); then
    /// the statement's (file, offset). Returns the buffer and its length in words.
    fn wave_site(&mut self) -> (Value, Value) {
        let loops = self.wave_loops.clone();
        let words = 4 * loops.len() + 2;
        let s = self.slot((words * 4) as u32);
        let buf = self.b.ins().stack_addr(PTR, s, 0);
        let put = |g: &mut Self, i: usize, v: Value| {
            g.b.ins().store(flags(), v, buf, (i * 4) as i32);
        };
        for (i, (span, counter)) in loops.iter().enumerate() {
            let file = self.iconst(span.file.0 as i64);
            let offset = self.iconst(span.start as i64);
            let mark = self.iconst(u32::MAX as i64);
            let n = self.b.use_var(*counter);
            put(self, 4 * i, file);
            put(self, 4 * i + 1, offset);
            put(self, 4 * i + 2, mark);
            put(self, 4 * i + 3, n);
        }
        let file = self.iconst(self.span.file.0 as i64);
        let offset = self.iconst(self.span.start as i64);
        put(self, words - 2, file);
        put(self, words - 1, offset);
        let len = self.iconst(words as i64);
        (buf, len)
    }

    /// Whether a block has a wave intrinsic that needs lanes, or calls a function that does.
    fn reaches_wave(&self, b: &ir::Block) -> bool {
        b.iter().any(|(s, _)| match s {
            ir::Stmt::Wave { op, .. } => op.needs_lanes(),
            ir::Stmt::Call(f, ..) => self.wave_funcs.get(f.0 as usize) == Some(&true),
            ir::Stmt::If(_, a, b) | ir::Stmt::Loop(a, b) => {
                self.reaches_wave(a) || self.reaches_wave(b)
            }
            _ => false,
        })
    }
}
