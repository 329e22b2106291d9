//! Expressions: operators, conversions, swizzles, per-lane evaluation.

use super::*;

impl Gen<'_, '_> {
    pub(super) fn expr(&mut self, id: ir::ExprId) -> R<Value> {
        let e = self.f.expr(id);
        let ty = e.ty.clone();
        if let Some(v) = self.folded(id, &ty) {
            return Ok(v);
        }
        if let Type::Matrix(k, r, c) = ty {
            if let Some(v) = self.matrix_expr(&e.kind, k, r, c)? {
                return Ok(v);
            }
        }
        if let (Type::Vector(k, n), true) = (&ty, is_wide(&ty)) {
            if let Some(v) = self.wide_expr(&e.kind, *k, *n)? {
                return Ok(v);
            }
        }
        match &e.kind {
            ExprKind::Literal(l) => Ok(match l {
                ir::Literal::Bool(b) => self.b.ins().iconst(types::I8, *b as i64),
                ir::Literal::Int(i) => self.iconst(*i as i64),
                ir::Literal::Uint(u) => self.iconst(*u as i32 as i64),
                ir::Literal::Float(f) => self.b.ins().f32const(*f),
                ir::Literal::Int64(i) => self.b.ins().iconst(types::I64, *i),
                ir::Literal::Uint64(u) => self.b.ins().iconst(types::I64, *u as i64),
                ir::Literal::Double(d) => self.b.ins().f64const(*d),
            }),
            ExprKind::Load(p) => self.read(p),
            ExprKind::Compose(parts) => {
                let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
                let mut lanes = Vec::new();
                for p in parts {
                    let pt = self.f.expr(*p).ty.clone();
                    let v = self.expr(*p)?;
                    for i in 0..pt.components().unwrap_or(1) {
                        lanes.push(self.lane(v, &pt, i));
                    }
                }
                Ok(self.build(k, &lanes))
            }
            ExprKind::Splat(v) => {
                let st = self.f.expr(*v).ty.clone();
                let x = self.expr(*v)?;
                let n = ty.components().unwrap_or(1) as usize;
                let k = st.scalar_kind().unwrap_or(ScalarKind::Float);
                Ok(self.build(k, &vec![x; n]))
            }
            ExprKind::Swizzle(v, pat) => {
                let st = self.f.expr(*v).ty.clone();
                let x = self.expr(*v)?;
                Ok(self.swizzle(x, &st, pat))
            }
            ExprKind::Unary(op, v) => {
                let x = self.expr(*v)?;
                let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
                Ok(match op {
                    ir::UnaryOp::Neg if k.is_float() => self.b.ins().fneg(x),
                    ir::UnaryOp::Neg => self.b.ins().ineg(x),
                    ir::UnaryOp::BitNot => self.b.ins().bnot(x),
                    ir::UnaryOp::Not => {
                        if ty.components() == Some(1) {
                            self.b.ins().bxor_imm_s(x, 1)
                        } else {
                            let one = self.iconst(1);
                            let ones = self.b.ins().splat(types::I32X4, one);
                            self.b.ins().bxor(x, ones)
                        }
                    }
                })
            }
            ExprKind::Binary(op, a, b) => {
                let ot = self.f.expr(*a).ty.clone();
                let x = self.expr(*a)?;
                let y = self.expr(*b)?;
                self.binary(*op, &ot, x, y)
            }
            ExprKind::Convert(v) => {
                let st = self.f.expr(*v).ty.clone();
                let x = self.expr(*v)?;
                self.convert(x, &st, &ty)
            }
            ExprKind::Select(c, a, b) => {
                let ct = self.f.expr(*c).ty.clone();
                let cv = self.expr(*c)?;
                let x = self.expr(*a)?;
                let y = self.expr(*b)?;
                if ct.components() == Some(1) {
                    Ok(self.b.ins().select(cv, x, y))
                } else {
                    let mask = self.b.ins().ineg(cv);
                    let vt = value_type(&ty).unwrap_or(types::I32X4);
                    let mask = if vt == types::F32X4 {
                        self.b.ins().bitcast(
                            types::F32X4,
                            MemFlagsData::new().with_endianness(cl::Endianness::Little),
                            mask,
                        )
                    } else {
                        mask
                    };
                    Ok(self.b.ins().bitselect(mask, x, y))
                }
            }
            ExprKind::Math(f, args) => self.math(*f, args, &ty),
            ExprKind::SystemValue(sv) => {
                match (dxr_abi::ctx_system_value(*sv), self.stage) {
                    // In an entry the stage is known: a value the runtime fills in for it is
                    // read from the context, with no test.
                    (Some((offset, stages)), Some(stage)) if stages.contains(stage) => {
                        let field = self.b.ins().iadd_imm_s(self.ctx, offset as i64);
                        return self.load_value(&ty, field, 0);
                    }
                    // A callee reads it from the context when the running stage has it there
                    // (two host calls per ray were a tenth of a simple shader's time), else
                    // asks the host, which reports a stage the table does not allow.
                    (Some((offset, stages)), None) => {
                        let stage =
                            self.b
                                .ins()
                                .load(types::I32, flags(), self.ctx, ctx_offsets::STAGE);
                        let one = self.iconst(1);
                        let bit = self.b.ins().ishl(one, stage);
                        let allowed = self.b.ins().band_imm_u(bit, stages.0 as i64);
                        // The value is read from where it is: the context, or the host's answer.
                        let ask = self.b.create_block();
                        let go_on = self.b.create_block();
                        self.b.append_block_param(go_on, PTR);
                        let field = self.b.ins().iadd_imm_s(self.ctx, offset as i64);
                        self.b
                            .ins()
                            .brif(allowed, go_on, &[BlockArg::Value(field)], ask, &[]);
                        self.b.set_cold_block(ask);
                        self.b.switch_to_block(ask);
                        let out = self.host_system_value(*sv)?;
                        self.b.ins().jump(go_on, &[BlockArg::Value(out)]);
                        self.b.switch_to_block(go_on);
                        let at = self.b.block_params(go_on)[0];
                        return self.load_value(&ty, at, 0);
                    }
                    // Not in the context, or not for this entry's stage: the host's answer.
                    _ => {}
                }
                let out = self.host_system_value(*sv)?;
                match sv.info().returns {
                    ValueType::Bool => Ok(self.load_scalar(ScalarKind::Bool, out, 0)),
                    _ => self.load_value(&ty, out, 0),
                }
            }
            ExprKind::MatrixResize(_) => invariant("matrix resize with a non-matrix result"),
            ExprKind::ResourceSlot(g) => {
                let ir::GlobalKind::Resource { slot, .. } = self.m.global(*g).kind else {
                    return invariant("resource slot of a non-resource");
                };
                let s = self.slot_value(slot);
                Ok(self.b.ins().iadd_imm_s(s, 1))
            }
            ExprKind::ResourceInfo(g, what) => {
                let ir::GlobalKind::Resource { slot, .. } = self.m.global(*g).kind else {
                    return invariant("resource info of a non-resource");
                };
                let desc = self.resource_desc(slot);
                Ok(match what {
                    ir::ResourceInfo::Width => {
                        self.b.ins().load(types::I32, flags(), desc, rd::WIDTH)
                    }
                    ir::ResourceInfo::Height => {
                        self.b.ins().load(types::I32, flags(), desc, rd::HEIGHT)
                    }
                    ir::ResourceInfo::Depth => {
                        self.b.ins().load(types::I32, flags(), desc, rd::DEPTH)
                    }
                    ir::ResourceInfo::Cubes => {
                        let d = self.b.ins().load(types::I32, flags(), desc, rd::DEPTH);
                        self.b.ins().udiv_imm_u(d, 6)
                    }
                    ir::ResourceInfo::Stride => {
                        self.b.ins().load(types::I32, flags(), desc, rd::STRIDE)
                    }
                    ir::ResourceInfo::Bytes => {
                        let l = self.b.ins().load(types::I64, flags(), desc, rd::LEN);
                        self.b.ins().ireduce(types::I32, l)
                    }
                })
            }
            ExprKind::RawLoad(g, addr) => {
                let a = self.expr(*addr)?;
                let (ptr, ok) = self.raw_address(*g, a, self.m.size_of(&ty))?;
                self.load_if(&ty, ptr, ok, types::I32)
            }
            ExprKind::Gather {
                texture,
                sampler,
                uv,
                channel,
                compare,
            } => {
                let [tsv, ssv, u, v] = self.sampling_2d(*texture, *sampler, *uv)?;
                let s = self.slot(16);
                let out = self.b.ins().stack_addr(PTR, s, 0);
                let c = self.iconst(*channel as i64);
                match compare {
                    Some(r) => {
                        let r = self.expr(*r)?;
                        self.host_call(HostFn::GatherCmp, &[tsv, ssv, u, v, c, r, out])?;
                    }
                    None => self.host_call(HostFn::Gather, &[tsv, ssv, u, v, c, out])?,
                }
                self.load_value(&ty, out, 0)
            }
            ExprKind::SampleCmp {
                texture,
                sampler,
                uv,
                compare,
            } => {
                let [tsv, ssv, u, v] = self.sampling_2d(*texture, *sampler, *uv)?;
                let r = self.expr(*compare)?;
                let s = self.slot(4);
                let out = self.b.ins().stack_addr(PTR, s, 0);
                self.host_call(HostFn::SampleCmp, &[tsv, ssv, u, v, r, out])?;
                self.load_value(&ty, out, 0)
            }
            ExprKind::Sample {
                texture,
                sampler,
                uv,
                lod,
            } => {
                let (ts, ss) = self.texture_sampler_slots(*texture, *sampler)?;
                let uvt = self.f.expr(*uv).ty.clone();
                let uvv = self.expr(*uv)?;
                let l = self.expr(*lod)?;
                if let ir::GlobalKind::Resource {
                    ty: ir::ResourceType::Texture(shape, ..),
                    ..
                } = self.m.global(*texture).kind
                {
                    // Layered shapes: the (u, v, w) vector goes by pointer.
                    let cs = self.slot(16);
                    let cp = self.b.ins().stack_addr(PTR, cs, 0);
                    self.store_value(&Type::vec(ScalarKind::Float, 4), uvv, cp, 0)?;
                    let s = self.slot(16);
                    let out = self.b.ins().stack_addr(PTR, s, 0);
                    let tsv = self.slot_value(ts);
                    let ssv = self.slot_value(ss);
                    let shv = self.iconst(shape as i64);
                    self.host_call(HostFn::SampleLayers, &[tsv, ssv, shv, cp, l, out])?;
                    return self.load_value(&ty, out, 0);
                }
                let u = self.lane(uvv, &uvt, 0);
                let v = self.lane(uvv, &uvt, 1);
                let s = self.slot(16);
                let out = self.b.ins().stack_addr(PTR, s, 0);
                let tsv = self.slot_value(ts);
                let ssv = self.slot_value(ss);
                self.host_call(HostFn::Sample, &[tsv, ssv, u, v, l, out])?;
                self.load_value(&ty, out, 0)
            }
            ExprKind::TextureLoad(g, coord) => {
                let c = self.expr(*coord)?;
                let (addr, inb, _) = self.texel(*g, c)?;
                self.load_if(&ty, addr, inb, types::F32X4)
            }
        }
    }

    /// Applies a scalar operation lane by lane (for operations Cranelift has no SIMD form of).
    pub(super) fn per_lane(
        &mut self,
        t: &Type,
        rk: ScalarKind,
        x: Value,
        y: Value,
        f: &mut dyn FnMut(&mut Self, Value, Value) -> Value,
    ) -> Value {
        let n = t.components().unwrap_or(1);
        if n == 1 {
            return f(self, x, y);
        }
        let lanes: Vec<Value> = (0..n)
            .map(|i| {
                let a = self.lane(x, t, i);
                let b = self.lane(y, t, i);
                f(self, a, b)
            })
            .collect();
        self.build(rk, &lanes)
    }

    pub(super) fn binary(&mut self, op: ir::BinaryOp, t: &Type, x: Value, y: Value) -> R<Value> {
        use ir::BinaryOp as B;
        let k = t.scalar_kind().unwrap_or(ScalarKind::Float);
        if let (Type::Vector(_, n), true) = (t, is_wide(t)) {
            let mut lanes = Vec::new();
            for i in 0..*n {
                let a = self.lane(x, t, i);
                let b = self.lane(y, t, i);
                lanes.push(self.binary(op, &Type::Scalar(k), a, b)?);
            }
            let rk = if op.is_comparison() {
                ScalarKind::Bool
            } else {
                k
            };
            return Ok(self.build(rk, &lanes));
        }
        let vector = t.components() != Some(1);
        if op.is_comparison() {
            let v = if k.is_float() {
                let cc = match op {
                    B::Eq => FloatCC::Equal,
                    B::Ne => FloatCC::NotEqual,
                    B::Lt => FloatCC::LessThan,
                    B::Le => FloatCC::LessThanOrEqual,
                    B::Gt => FloatCC::GreaterThan,
                    _ => FloatCC::GreaterThanOrEqual,
                };
                self.b.ins().fcmp(cc, x, y)
            } else {
                let signed = k.is_signed();
                let cc = match (op, signed) {
                    (B::Eq, _) => IntCC::Equal,
                    (B::Ne, _) => IntCC::NotEqual,
                    (B::Lt, true) => IntCC::SignedLessThan,
                    (B::Le, true) => IntCC::SignedLessThanOrEqual,
                    (B::Gt, true) => IntCC::SignedGreaterThan,
                    (B::Ge, true) => IntCC::SignedGreaterThanOrEqual,
                    (B::Lt, false) => IntCC::UnsignedLessThan,
                    (B::Le, false) => IntCC::UnsignedLessThanOrEqual,
                    (B::Gt, false) => IntCC::UnsignedGreaterThan,
                    _ => IntCC::UnsignedGreaterThanOrEqual,
                };
                self.b.ins().icmp(cc, x, y)
            };
            if vector {
                // Lane masks (all ones) → 0/1 lanes.
                let v = if k == ScalarKind::Float {
                    self.b.ins().bitcast(
                        types::I32X4,
                        MemFlagsData::new().with_endianness(cl::Endianness::Little),
                        v,
                    )
                } else {
                    v
                };
                return Ok(self.b.ins().ushr_imm_s(v, 31));
            }
            return Ok(v);
        }
        let float = k.is_float();
        Ok(match (op, k) {
            (B::Add, _) if float => self.b.ins().fadd(x, y),
            (B::Sub, _) if float => self.b.ins().fsub(x, y),
            (B::Mul, _) if float => self.b.ins().fmul(x, y),
            (B::Div, _) if float => self.b.ins().fdiv(x, y),
            (B::Rem, _) if float => {
                // fmod-style: x - y * trunc(x / y), the sign of x.
                let q = self.b.ins().fdiv(x, y);
                let t = self.b.ins().trunc(q);
                let m = self.b.ins().fmul(y, t);
                self.b.ins().fsub(x, m)
            }
            (B::Add, _) => self.b.ins().iadd(x, y),
            (B::Sub, _) => self.b.ins().isub(x, y),
            (B::Mul, _) => self.b.ins().imul(x, y),
            (B::Div | B::Rem, _) => {
                let signed = k.is_signed();
                let rem = op == B::Rem;
                self.per_lane(t, k, x, y, &mut |g, a, b| g.guarded_div(a, b, signed, rem))
            }
            (B::Shl | B::Shr, _) => {
                let signed = k.is_signed();
                let left = op == B::Shl;
                let mask = k.size() as i64 * 8 - 1;
                self.per_lane(t, k, x, y, &mut |g, a, b| {
                    // Shift counts are masked to the operand width (DXC).
                    let s = g.b.ins().band_imm_s(b, mask);
                    if left {
                        g.b.ins().ishl(a, s)
                    } else if signed {
                        g.b.ins().sshr(a, s)
                    } else {
                        g.b.ins().ushr(a, s)
                    }
                })
            }
            (B::And | B::LogicalAnd, _) => self.b.ins().band(x, y),
            (B::Or | B::LogicalOr, _) => self.b.ins().bor(x, y),
            (B::Xor, _) => self.b.ins().bxor(x, y),
            _ => return invariant(format!("binary {} on {:?}", op.name(), k)),
        })
    }

    /// Integer division without traps: x / 0 gives 0xFFFFFFFF (D3D's unsigned rule, also used for
    /// signed as our policy), and INT_MIN / -1 wraps.
    pub(super) fn guarded_div(&mut self, a: Value, b: Value, signed: bool, rem: bool) -> Value {
        let ty = self.b.func.dfg.value_type(a);
        let is_zero = self.b.ins().icmp_imm_s(IntCC::Equal, b, 0);
        let one = self.b.ins().iconst(ty, 1);
        let mut safe = self.b.ins().select(is_zero, one, b);
        if signed {
            let int_min = if ty == types::I64 {
                i64::MIN
            } else {
                i32::MIN as i64
            };
            let min = self.b.ins().icmp_imm_s(IntCC::Equal, a, int_min);
            let neg1 = self.b.ins().icmp_imm_s(IntCC::Equal, b, -1);
            let both = self.b.ins().band(min, neg1);
            safe = self.b.ins().select(both, one, safe);
        }
        let r = match (signed, rem) {
            (true, false) => self.b.ins().sdiv(a, safe),
            (true, true) => self.b.ins().srem(a, safe),
            (false, false) => self.b.ins().udiv(a, safe),
            (false, true) => self.b.ins().urem(a, safe),
        };
        let all = self.b.ins().iconst(ty, -1);
        self.b.ins().select(is_zero, all, r)
    }

    /// A constant expression built of operators (`convert.float(2i)`, `neg.int(1i)`, `float2(2,
    /// -2)`) as a constant: sema writes many, and Cranelift does not fold conversions or lane
    /// inserts. The value comes from the interpreter's evaluator, so the JIT and its oracle
    /// agree by construction.
    fn folded(&mut self, id: ir::ExprId, ty: &Type) -> Option<Value> {
        let e = self.f.expr(id);
        if !matches!(
            e.kind,
            ExprKind::Convert(_)
                | ExprKind::Unary(..)
                | ExprKind::Binary(..)
                | ExprKind::Compose(_)
                | ExprKind::Splat(_)
        ) {
            return None;
        }
        let (k, n) = match *ty {
            Type::Scalar(k) => (k, 1),
            Type::Vector(k, n) => (k, n as usize),
            _ => return None,
        };
        if k.is_64bit() || n > 4 {
            return None;
        }
        let lanes = dxr_interp::eval_const(self.f, id)?;
        if lanes.len() != n {
            return None;
        }
        let word = |l: u64| {
            if k == ScalarKind::Bool {
                (l & 1) as u32
            } else {
                l as u32
            }
        };
        if n == 1 {
            return Some(match k {
                ScalarKind::Float => self.b.ins().f32const(f32::from_bits(word(lanes[0]))),
                ScalarKind::Bool => self.b.ins().iconst(types::I8, word(lanes[0]) as i64),
                _ => self.iconst(word(lanes[0]) as i32 as i64),
            });
        }
        // Lanes past `n` hold lane 0, as `build` leaves them.
        let bytes: Vec<u8> = (0..4)
            .flat_map(|i| word(lanes[if i < n { i } else { 0 }]).to_le_bytes())
            .collect();
        let c = self.b.func.dfg.constants.insert(bytes.into());
        let vt = if k == ScalarKind::Float {
            types::F32X4
        } else {
            types::I32X4
        };
        Some(self.b.ins().vconst(vt, c))
    }

    pub(super) fn convert(&mut self, x: Value, from: &Type, to: &Type) -> R<Value> {
        let (Some(kf), Some(kt)) = (from.scalar_kind(), to.scalar_kind()) else {
            return invariant("conversion of a non-value");
        };
        if let (Type::Vector(..), Type::Vector(..)) = (from, to) {
            // 32-bit lanes convert as one vector operation, rounded and saturated as the
            // scalar ones (they are WebAssembly's, exact IEEE semantics).
            use ScalarKind::*;
            match (kf, kt) {
                (Int, Uint) | (Uint, Int) => return Ok(x),
                (Int, Float) => return Ok(self.b.ins().fcvt_from_sint(types::F32X4, x)),
                (Uint, Float) => return Ok(self.b.ins().fcvt_from_uint(types::F32X4, x)),
                (Float, Int) => return Ok(self.b.ins().fcvt_to_sint_sat(types::I32X4, x)),
                (Float, Uint) => return Ok(self.b.ins().fcvt_to_uint_sat(types::I32X4, x)),
                _ => {}
            }
        }
        let n = to.components().unwrap_or(1);
        let lanes: Vec<Value> = (0..n)
            .map(|i| {
                let l = self.lane(x, from, i);
                self.convert_scalar(l, kf, kt)
            })
            .collect();
        Ok(self.build(kt, &lanes))
    }

    pub(super) fn convert_scalar(&mut self, x: Value, from: ScalarKind, to: ScalarKind) -> Value {
        use ScalarKind::*;
        let tt = Self::mem_scalar(to);
        match (from, to) {
            _ if from == to => x,
            (Bool, Float | Double) => {
                let i = self.b.ins().uextend(types::I32, x);
                self.b.ins().fcvt_from_uint(tt, i)
            }
            (Bool, _) => self.b.ins().uextend(tt, x),
            (Float | Double, Bool) => {
                let z = self.fzero(from);
                self.b.ins().fcmp(FloatCC::NotEqual, x, z)
            }
            (_, Bool) => self.b.ins().icmp_imm_s(IntCC::NotEqual, x, 0),
            (Float, Double) => self.b.ins().fpromote(types::F64, x),
            (Double, Float) => self.demote(x),
            (Float | Double, _) if to.is_signed() => self.b.ins().fcvt_to_sint_sat(tt, x),
            (Float | Double, _) => self.b.ins().fcvt_to_uint_sat(tt, x),
            (_, Float | Double) if from.is_signed() => self.b.ins().fcvt_from_sint(tt, x),
            (_, Float | Double) => self.b.ins().fcvt_from_uint(tt, x),
            // Integer to integer: same width keeps the bits; narrower wraps; wider extends by
            // the source's signedness.
            _ if from.size() == to.size() => x,
            _ if from.size() > to.size() => self.b.ins().ireduce(tt, x),
            _ if from.is_signed() => self.b.ins().sextend(tt, x),
            _ => self.b.ins().uextend(tt, x),
        }
    }

    /// `0.0` of a float kind.
    pub(super) fn fzero(&mut self, k: ScalarKind) -> Value {
        if k == ScalarKind::Double {
            self.b.ins().f64const(0.0)
        } else {
            self.b.ins().f32const(0.0)
        }
    }

    /// `double` → `float` rounding toward zero, a finite overflow giving the largest finite
    /// float (fact sheet §9.3): round to nearest, then step one ulp toward zero when that went
    /// away from zero. INF and NaN pass through.
    pub(super) fn demote(&mut self, x: Value) -> Value {
        let f = self.b.ins().fdemote(types::F32, x);
        let back = self.b.ins().fpromote(types::F64, f);
        let ab = self.b.ins().fabs(back);
        let ax = self.b.ins().fabs(x);
        let away = self.b.ins().fcmp(FloatCC::GreaterThan, ab, ax);
        let bits = self.bitcast_to(f, types::I32);
        let down = self.b.ins().iadd_imm_s(bits, -1);
        let bits = self.b.ins().select(away, down, bits);
        self.bitcast_to(bits, types::F32)
    }

    pub(super) fn bitcast_to(&mut self, x: Value, to: cl::Type) -> Value {
        let le = MemFlagsData::new().with_endianness(cl::Endianness::Little);
        if self.b.func.dfg.value_type(x) == to {
            x
        } else {
            self.b.ins().bitcast(to, le, x)
        }
    }

    /// Asks the host for system value `sv`: the address of its answer.
    fn host_system_value(&mut self, sv: dxr_abi::Intrinsic) -> R<Value> {
        let words = sv.info().returns.words() as u32;
        let ss = self.slot(4 * words.max(1));
        let out = self.b.ins().stack_addr(PTR, ss, 0);
        let i = self.iconst(sv as i64);
        self.host_call(HostFn::SysVal, &[i, out])?;
        Ok(out)
    }

    /// A fresh r × c row-major matrix whose element (i, j) is element `src(i, j)` (an index into
    /// the row-major elements) of the matrix at `m`.
    pub(super) fn rearrange(
        &mut self,
        m: Value,
        k: ScalarKind,
        r: u8,
        c: u8,
        src: impl Fn(i32, i32) -> i32,
    ) -> Value {
        let dst = self.mat_slot(k, r, c);
        let w = k.size() as i32;
        let t = Self::mem_scalar(k);
        for i in 0..r as i32 {
            for j in 0..c as i32 {
                let v = self.b.ins().load(t, flags(), m, src(i, j) * w);
                self.b.ins().store(flags(), v, dst, (i * c as i32 + j) * w);
            }
        }
        dst
    }

    /// A 64-bit integer result of a bit count as `uint`.
    pub(super) fn narrow_to_i32(&mut self, v: Value) -> Value {
        if self.b.func.dfg.value_type(v) == types::I64 {
            self.b.ins().ireduce(types::I32, v)
        } else {
            v
        }
    }

    /// `-v` (64-bit vectors lane by lane).
    pub(super) fn negate(&mut self, v: Value, t: &Type) -> Value {
        let k = t.scalar_kind().unwrap_or(ScalarKind::Float);
        if is_wide(t) {
            return self.map1(t, k, v, &mut |g, l| {
                if k.is_float() {
                    g.b.ins().fneg(l)
                } else {
                    g.b.ins().ineg(l)
                }
            });
        }
        if k.is_float() {
            self.b.ins().fneg(v)
        } else {
            self.b.ins().ineg(v)
        }
    }

    /// The operands of a 2D sampling host call: texture slot, sampler slot, u, v.
    fn sampling_2d(
        &mut self,
        texture: ir::GlobalId,
        sampler: ir::GlobalId,
        uv: ir::ExprId,
    ) -> R<[Value; 4]> {
        let (ts, ss) = self.texture_sampler_slots(texture, sampler)?;
        let uvt = self.f.expr(uv).ty.clone();
        let uvv = self.expr(uv)?;
        let u = self.lane(uvv, &uvt, 0);
        let v = self.lane(uvv, &uvt, 1);
        let tsv = self.slot_value(ts);
        let ssv = self.slot_value(ss);
        Ok([tsv, ssv, u, v])
    }
}
