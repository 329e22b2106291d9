//! The math intrinsics.

use super::*;

impl Gen<'_, '_> {
    /// IEEE minNum/maxNum: the non-NaN operand wins (Cranelift's fmin/fmax propagate NaN).
    pub(super) fn min_max_float(&mut self, x: Value, y: Value, max: bool, vector: bool) -> Value {
        let r = if max {
            self.b.ins().fmax(x, y)
        } else {
            self.b.ins().fmin(x, y)
        };
        let xn = self.b.ins().fcmp(FloatCC::Unordered, x, x);
        let yn = self.b.ins().fcmp(FloatCC::Unordered, y, y);
        if vector {
            let le = MemFlagsData::new().with_endianness(cl::Endianness::Little);
            let xn = self.b.ins().bitcast(types::F32X4, le, xn);
            let yn = self.b.ins().bitcast(types::F32X4, le, yn);
            let r = self.b.ins().bitselect(xn, y, r);
            self.b.ins().bitselect(yn, x, r)
        } else {
            let r = self.b.ins().select(xn, y, r);
            self.b.ins().select(yn, x, r)
        }
    }

    /// Σ x[i]·y[i] in lane order, so the result does not depend on the vector width.
    pub(super) fn dot(&mut self, x: Value, y: Value, t: &Type) -> Value {
        let p = self.b.ins().fmul(x, y);
        let n = t.components().unwrap_or(1);
        let mut acc = self.lane(p, t, 0);
        for i in 1..n {
            let l = self.lane(p, t, i);
            acc = self.b.ins().fadd(acc, l);
        }
        acc
    }

    /// Applies `f` to each lane of `x` (of type `t`), building a value of kind `out`.
    pub(super) fn map1(
        &mut self,
        t: &Type,
        out: ScalarKind,
        x: Value,
        f: &mut dyn FnMut(&mut Self, Value) -> Value,
    ) -> Value {
        let n = t.components().unwrap_or(1);
        let lanes: Vec<Value> = (0..n)
            .map(|i| {
                let l = self.lane(x, t, i);
                f(self, l)
            })
            .collect();
        self.build(out, &lanes)
    }

    pub(super) fn fconst(&mut self, t: &Type, v: f32) -> Value {
        let c = self.b.ins().f32const(v);
        if t.components() == Some(1) {
            c
        } else {
            self.b.ins().splat(types::F32X4, c)
        }
    }

    pub(super) fn int_dot(&mut self, x: Value, y: Value, t: &Type) -> Value {
        let p = self.b.ins().imul(x, y);
        let n = t.components().unwrap_or(1);
        let mut acc = self.lane(p, t, 0);
        for i in 1..n {
            let l = self.lane(p, t, i);
            acc = self.b.ins().iadd(acc, l);
        }
        acc
    }

    /// The determinant of a row-major n×n matrix by Laplace expansion along the first row.
    pub(super) fn determinant(&mut self, m: &[Value], n: usize) -> Value {
        if n == 1 {
            return m[0];
        }
        if n == 2 {
            let a = self.b.ins().fmul(m[0], m[3]);
            let b = self.b.ins().fmul(m[1], m[2]);
            return self.b.ins().fsub(a, b);
        }
        let mut acc: Option<Value> = None;
        for j in 0..n {
            let minor: Vec<Value> = (1..n)
                .flat_map(|r| (0..n).filter(move |c| *c != j).map(move |c| r * n + c))
                .map(|i| m[i])
                .collect();
            let d = self.determinant(&minor, n - 1);
            let t = self.b.ins().fmul(m[j], d);
            acc = Some(match acc {
                None => t,
                Some(a) if j % 2 == 1 => self.b.ins().fsub(a, t),
                Some(a) => self.b.ins().fadd(a, t),
            });
        }
        acc.unwrap_or(m[0])
    }

    pub(super) fn frac(&mut self, x: Value) -> Value {
        let f = self.b.ins().floor(x);
        self.b.ins().fsub(x, f)
    }

    pub(super) fn math(&mut self, f: ir::MathFn, args: &[ir::ExprId], rty: &Type) -> R<Value> {
        use dxr_abi::MathOp as O;
        use ir::MathFn as M;
        if f == M::Mul {
            return self.mul_vector(args, rty);
        }
        let at = self.f.expr(args[0]).ty.clone();
        let mut v = Vec::new();
        for a in args {
            v.push(self.expr(*a)?);
        }
        let k = at.scalar_kind().unwrap_or(ScalarKind::Float);
        let vector = at.components() != Some(1);
        let float = k.is_float();
        Ok(match f {
            M::Mul | M::Transpose => return invariant("matrix-valued math on the scalar path"),
            M::Determinant => {
                // `v[0]` points at the row-major matrix.
                let Some((n, _)) = at.matrix_dims() else {
                    return invariant("determinant of a non-matrix");
                };
                let n = n as usize;
                let elems: Vec<Value> = (0..n * n)
                    .map(|i| self.load_scalar(ScalarKind::Float, v[0], i as i32 * 4))
                    .collect();
                self.determinant(&elems, n)
            }
            M::Faceforward => {
                // dot(i, ng) < 0 ? n : −n
                let d = self.dot(v[1], v[2], &at);
                let zero = self.b.ins().f32const(0.0);
                let lt = self.b.ins().fcmp(FloatCC::LessThan, d, zero);
                let neg = self.b.ins().fneg(v[0]);
                let lanes: Vec<Value> = (0..at.components().unwrap_or(1))
                    .map(|i| {
                        let p = self.lane(v[0], &at, i);
                        let q = self.lane(neg, &at, i);
                        self.b.ins().select(lt, p, q)
                    })
                    .collect();
                self.build(ScalarKind::Float, &lanes)
            }
            M::Ldexp => {
                let e = self.map1(&at, ScalarKind::Float, v[1], &mut |g, x| {
                    g.host_math(O::Exp2, x, None)
                });
                self.b.ins().fmul(v[0], e)
            }
            M::Frexp | M::FrexpExponent => {
                // Bits: exponent field e8 = (u >> 23) & 0xFF. Zero and denormals (e8 = 0) give
                // 0 and 0; otherwise the mantissa keeps the sign with the exponent field set to
                // 126 (so it lies in [0.5, 1)) and the exponent is e8 − 126.
                let lanes: Vec<Value> = (0..at.components().unwrap_or(1))
                    .map(|i| {
                        let x = self.lane(v[0], &at, i);
                        let u = self.bitcast_to(x, types::I32);
                        let e8 = self.b.ins().ushr_imm_u(u, 23);
                        let e8 = self.b.ins().band_imm_u(e8, 0xFF);
                        let zero_i = self.b.ins().iconst(types::I32, 0);
                        let is_zero = self.b.ins().icmp_imm_u(IntCC::Equal, e8, 0);
                        if f == M::FrexpExponent {
                            let e = self.b.ins().iadd_imm_s(e8, -126);
                            let e = self.b.ins().select(is_zero, zero_i, e);
                            self.b.ins().fcvt_from_sint(types::F32, e)
                        } else {
                            let m = self.b.ins().band_imm_u(u, 0x807F_FFFF);
                            let m = self.b.ins().bor_imm_u(m, 0x3F00_0000);
                            let m = self.b.ins().select(is_zero, zero_i, m);
                            self.bitcast_to(m, types::F32)
                        }
                    })
                    .collect();
                self.build(ScalarKind::Float, &lanes)
            }
            M::Dot => self.dot_any(v[0], v[1], &at)?,
            M::Length => {
                let d = self.dot(v[0], v[0], &at);
                self.b.ins().sqrt(d)
            }
            M::Distance => {
                let d = self.b.ins().fsub(v[0], v[1]);
                let s = self.dot(d, d, &at);
                self.b.ins().sqrt(s)
            }
            M::Normalize => {
                let d = self.dot(v[0], v[0], &at);
                let s = self.b.ins().sqrt(d);
                let one = self.b.ins().f32const(1.0);
                let r = self.b.ins().fdiv(one, s);
                let r = if vector {
                    self.b.ins().splat(types::F32X4, r)
                } else {
                    r
                };
                self.b.ins().fmul(v[0], r)
            }
            M::Reflect => {
                let d = self.dot(v[0], v[1], &at);
                let two = self.b.ins().f32const(2.0);
                let d2 = self.b.ins().fmul(two, d);
                let d2 = if vector {
                    self.b.ins().splat(types::F32X4, d2)
                } else {
                    d2
                };
                let m = self.b.ins().fmul(d2, v[1]);
                self.b.ins().fsub(v[0], m)
            }
            M::Refract => {
                // d = dot(i, n); k = 1 − eta²(1 − d²); k ≥ 0 ? eta·i − (eta·d + sqrt(k))·n : 0
                let (i, n, eta) = (v[0], v[1], v[2]);
                let d = self.dot(i, n, &at);
                let one = self.b.ins().f32const(1.0);
                let d2 = self.b.ins().fmul(d, d);
                let omd = self.b.ins().fsub(one, d2);
                let e2 = self.b.ins().fmul(eta, eta);
                let t = self.b.ins().fmul(e2, omd);
                let kk = self.b.ins().fsub(one, t);
                let sk = self.b.ins().sqrt(kk);
                let ed = self.b.ins().fmul(eta, d);
                let c = self.b.ins().fadd(ed, sk);
                let (etav, cv) = if vector {
                    (
                        self.b.ins().splat(types::F32X4, eta),
                        self.b.ins().splat(types::F32X4, c),
                    )
                } else {
                    (eta, c)
                };
                let a = self.b.ins().fmul(etav, i);
                let bb = self.b.ins().fmul(cv, n);
                let r = self.b.ins().fsub(a, bb);
                let zero = self.b.ins().f32const(0.0);
                let ok = self.b.ins().fcmp(FloatCC::GreaterThanOrEqual, kk, zero);
                let z = self.zero(&at)?;
                self.b.ins().select(ok, r, z)
            }
            M::Cross => {
                let a: Vec<Value> = (0..3).map(|i| self.lane(v[0], &at, i)).collect();
                let b: Vec<Value> = (0..3).map(|i| self.lane(v[1], &at, i)).collect();
                let mut c = Vec::new();
                for (i, j) in [(1, 2), (2, 0), (0, 1)] {
                    let p = self.b.ins().fmul(a[i], b[j]);
                    let q = self.b.ins().fmul(a[j], b[i]);
                    c.push(self.b.ins().fsub(p, q));
                }
                self.build(ScalarKind::Float, &c)
            }
            M::Sqrt => self.b.ins().sqrt(v[0]),
            M::Rsqrt => {
                let s = self.b.ins().sqrt(v[0]);
                let one = self.fconst(&at, 1.0);
                self.b.ins().fdiv(one, s)
            }
            M::Rcp => {
                let one = self.fconst(&at, 1.0);
                self.b.ins().fdiv(one, v[0])
            }
            M::Floor => self.b.ins().floor(v[0]),
            M::Ceil => self.b.ins().ceil(v[0]),
            M::Trunc => self.b.ins().trunc(v[0]),
            M::Round => self.b.ins().nearest(v[0]),
            M::Frac => self.frac(v[0]),
            M::Abs => match k {
                ScalarKind::Float | ScalarKind::Double => self.b.ins().fabs(v[0]),
                ScalarKind::Int | ScalarKind::Int64 => self.b.ins().iabs(v[0]),
                _ => v[0],
            },
            M::Min | M::Max => {
                let max = f == M::Max;
                self.min_max(k, v[0], v[1], max, vector)
            }
            M::Clamp => {
                let lo = self.min_max(k, v[0], v[1], true, vector);
                self.min_max(k, lo, v[2], false, vector)
            }
            M::Saturate => {
                let z = self.fconst(&at, 0.0);
                let o = self.fconst(&at, 1.0);
                let lo = self.min_max_float(v[0], z, true, vector);
                self.min_max_float(lo, o, false, vector)
            }
            M::Lerp => {
                let d = self.b.ins().fsub(v[1], v[0]);
                let m = self.b.ins().fmul(v[2], d);
                self.b.ins().fadd(v[0], m)
            }
            M::Mad if float => {
                let m = self.b.ins().fmul(v[0], v[1]);
                self.b.ins().fadd(m, v[2])
            }
            M::Mad => {
                let m = self.b.ins().imul(v[0], v[1]);
                self.b.ins().iadd(m, v[2])
            }
            M::Fma => self.b.ins().fma(v[0], v[1], v[2]),
            M::Fmod => {
                // q = x/y; f = frac(|q|), negated when q < 0; result f·y (DXC's lowering).
                let (x, y) = (v[0], v[1]);
                let n = at.components().unwrap_or(1);
                let lanes: Vec<Value> = (0..n)
                    .map(|i| {
                        let a = self.lane(x, &at, i);
                        let b = self.lane(y, &at, i);
                        let q = self.b.ins().fdiv(a, b);
                        let aq = self.b.ins().fabs(q);
                        let fr = self.frac(aq);
                        let neg = self.b.ins().fneg(fr);
                        let zero = self.b.ins().f32const(0.0);
                        let lt = self.b.ins().fcmp(FloatCC::LessThan, q, zero);
                        let fr = self.b.ins().select(lt, neg, fr);
                        self.b.ins().fmul(fr, b)
                    })
                    .collect();
                self.build(ScalarKind::Float, &lanes)
            }
            M::Step => {
                // step(y, x) = x < y ? 0 : 1
                let (y, x) = (v[0], v[1]);
                let n = at.components().unwrap_or(1);
                let lanes: Vec<Value> = (0..n)
                    .map(|i| {
                        let yl = self.lane(y, &at, i);
                        let xl = self.lane(x, &at, i);
                        let lt = self.b.ins().fcmp(FloatCC::LessThan, xl, yl);
                        let zero = self.b.ins().f32const(0.0);
                        let one = self.b.ins().f32const(1.0);
                        self.b.ins().select(lt, zero, one)
                    })
                    .collect();
                self.build(ScalarKind::Float, &lanes)
            }
            M::Smoothstep => {
                // t = saturate((x − a)/(b − a)); t·t·(3 − 2t)
                let num = self.b.ins().fsub(v[2], v[0]);
                let den = self.b.ins().fsub(v[1], v[0]);
                let q = self.b.ins().fdiv(num, den);
                let z = self.fconst(&at, 0.0);
                let o = self.fconst(&at, 1.0);
                let lo = self.min_max_float(q, z, true, vector);
                let t = self.min_max_float(lo, o, false, vector);
                let two = self.fconst(&at, 2.0);
                let three = self.fconst(&at, 3.0);
                let tt = self.b.ins().fmul(two, t);
                let s = self.b.ins().fsub(three, tt);
                let t2 = self.b.ins().fmul(t, t);
                self.b.ins().fmul(t2, s)
            }
            M::Degrees => {
                let c = self.fconst(&at, 180.0 / std::f32::consts::PI);
                self.b.ins().fmul(v[0], c)
            }
            M::Radians => {
                let c = self.fconst(&at, std::f32::consts::PI / 180.0);
                self.b.ins().fmul(v[0], c)
            }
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
                let op = match f {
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
                self.transcendental(op, &at, v[0])
            }
            M::Exp | M::Log | M::Log10 if self.math == crate::MathMode::Precise => {
                let op = match f {
                    M::Exp => O::Exp,
                    M::Log => O::Log,
                    _ => O::Log10,
                };
                self.map1(&at, ScalarKind::Float, v[0], &mut |g, x| {
                    g.host_math(op, x, None)
                })
            }
            M::Exp => {
                // exp(x) = exp2(x · log2(e))
                let c = self.fconst(&at, std::f32::consts::LOG2_E);
                let x = self.b.ins().fmul(v[0], c);
                self.transcendental(O::Exp2, &at, x)
            }
            M::Log | M::Log10 => {
                let l = self.transcendental(O::Log2, &at, v[0]);
                let c = if f == M::Log {
                    std::f32::consts::LN_2
                } else {
                    std::f32::consts::LN_2 / std::f32::consts::LN_10
                };
                let c = self.fconst(&at, c);
                self.b.ins().fmul(l, c)
            }
            M::Pow => {
                let two = matches!(self.f.expr(args[1]).kind, ExprKind::Literal(ir::Literal::Float(x)) if x == 2.0);
                if two {
                    // A constant exponent of 2 is x·x (DXC), so pow(-2, 2) = 4.
                    self.b.ins().fmul(v[0], v[0])
                } else if self.math == crate::MathMode::Precise {
                    let n = at.components().unwrap_or(1);
                    let lanes: Vec<Value> = (0..n)
                        .map(|i| {
                            let x = self.lane(v[0], &at, i);
                            let y = self.lane(v[1], &at, i);
                            self.host_math(O::Pow, x, Some(y))
                        })
                        .collect();
                    self.build(ScalarKind::Float, &lanes)
                } else {
                    // pow(x, y) = exp2(y · log2(x)): NaN for x < 0 and for pow(0, 0).
                    let l = self.transcendental(O::Log2, &at, v[0]);
                    let p = self.b.ins().fmul(v[1], l);
                    self.transcendental(O::Exp2, &at, p)
                }
            }
            M::Atan2 => {
                let (y, x) = (v[0], v[1]);
                let n = at.components().unwrap_or(1);
                let lanes: Vec<Value> = (0..n)
                    .map(|i| {
                        let yl = self.lane(y, &at, i);
                        let xl = self.lane(x, &at, i);
                        self.host_math(O::Atan2, yl, Some(xl))
                    })
                    .collect();
                self.build(ScalarKind::Float, &lanes)
            }
            M::Sign => self.map1(&at, ScalarKind::Int, v[0], &mut |g, x| {
                let (gt, lt) = match k {
                    ScalarKind::Float | ScalarKind::Double => {
                        let z = g.fzero(k);
                        (
                            g.b.ins().fcmp(FloatCC::GreaterThan, x, z),
                            g.b.ins().fcmp(FloatCC::LessThan, x, z),
                        )
                    }
                    ScalarKind::Int | ScalarKind::Int64 => (
                        g.b.ins().icmp_imm_s(IntCC::SignedGreaterThan, x, 0),
                        g.b.ins().icmp_imm_s(IntCC::SignedLessThan, x, 0),
                    ),
                    _ => (
                        g.b.ins().icmp_imm_s(IntCC::NotEqual, x, 0),
                        g.b.ins().iconst(types::I8, 0),
                    ),
                };
                let gt = g.b.ins().uextend(types::I32, gt);
                let lt = g.b.ins().uextend(types::I32, lt);
                g.b.ins().isub(gt, lt)
            }),
            M::IsNan | M::IsInf | M::IsFinite => {
                self.map1(&at, ScalarKind::Bool, v[0], &mut |g, x| match f {
                    M::IsNan => g.b.ins().fcmp(FloatCC::Unordered, x, x),
                    _ => {
                        let a = g.b.ins().fabs(x);
                        let inf = g.b.ins().f32const(f32::INFINITY);
                        let cc = if f == M::IsInf {
                            FloatCC::Equal
                        } else {
                            FloatCC::LessThan
                        };
                        g.b.ins().fcmp(cc, a, inf)
                    }
                })
            }
            M::Any | M::All => {
                let n = at.components().unwrap_or(1);
                let mut acc: Option<Value> = None;
                for i in 0..n {
                    let l = self.lane(v[0], &at, i);
                    let b = self.convert_scalar(l, k, ScalarKind::Bool);
                    acc = Some(match acc {
                        None => b,
                        Some(a) if f == M::Any => self.b.ins().bor(a, b),
                        Some(a) => self.b.ins().band(a, b),
                    });
                }
                acc.unwrap_or_else(|| self.b.ins().iconst(types::I8, 0))
            }
            // Bit positions and counts are `uint` for 64-bit operands too.
            M::Countbits => self.map1(&at, ScalarKind::Uint, v[0], &mut |g, x| {
                let c = g.b.ins().popcnt(x);
                g.narrow_to_i32(c)
            }),
            M::Reversebits => {
                let out = if k.is_64bit() {
                    ScalarKind::Uint64
                } else {
                    ScalarKind::Uint
                };
                self.map1(&at, out, v[0], &mut |g, x| g.b.ins().bitrev(x))
            }
            M::Firstbitlow => self.map1(&at, ScalarKind::Uint, v[0], &mut |g, x| {
                let tz = g.b.ins().ctz(x);
                let tz = g.narrow_to_i32(tz);
                let none = g.iconst(-1);
                let zero = g.b.ins().icmp_imm_s(IntCC::Equal, x, 0);
                g.b.ins().select(zero, none, tz)
            }),
            M::Firstbithigh => self.map1(&at, ScalarKind::Uint, v[0], &mut |g, x| {
                // For signed kinds, the first bit that differs from the sign: search ~x when
                // x < 0.
                let x = if k.is_signed() {
                    let neg = g.b.ins().icmp_imm_s(IntCC::SignedLessThan, x, 0);
                    let inv = g.b.ins().bnot(x);
                    g.b.ins().select(neg, inv, x)
                } else {
                    x
                };
                let lz = g.b.ins().clz(x);
                let lz = g.narrow_to_i32(lz);
                let top = g.iconst(k.size() as i64 * 8 - 1);
                let idx = g.b.ins().isub(top, lz);
                let none = g.iconst(-1);
                let zero = g.b.ins().icmp_imm_s(IntCC::Equal, x, 0);
                g.b.ins().select(zero, none, idx)
            }),
            M::Asuint | M::Asint | M::Asfloat => {
                let to = value_type(rty).unwrap_or(types::I32);
                self.bitcast_to(v[0], to)
            }
            M::F32tof16 => self.map1(&at, ScalarKind::Uint, v[0], &mut |g, x| {
                let r = g.host_math(O::F32ToF16, x, None);
                g.bitcast_to(r, types::I32)
            }),
            M::F16tof32 => self.map1(&at, ScalarKind::Float, v[0], &mut |g, x| {
                let bits = g.bitcast_to(x, types::F32);
                g.host_math(O::F16ToF32, bits, None)
            }),
        })
    }

    /// The math intrinsics defined on 64-bit scalars, on one lane.
    pub(super) fn scalar_math64(&mut self, f: ir::MathFn, k: ScalarKind, v: &[Value]) -> R<Value> {
        use ir::MathFn as M;
        Ok(match f {
            M::Abs if k.is_float() => self.b.ins().fabs(v[0]),
            M::Abs if k.is_signed() => self.b.ins().iabs(v[0]),
            M::Abs => v[0],
            M::Min | M::Max => self.min_max(k, v[0], v[1], f == M::Max, false),
            M::Clamp => {
                let lo = self.min_max(k, v[0], v[1], true, false);
                self.min_max(k, lo, v[2], false, false)
            }
            M::Mad if k.is_float() => {
                let m = self.b.ins().fmul(v[0], v[1]);
                self.b.ins().fadd(m, v[2])
            }
            M::Mad => {
                let m = self.b.ins().imul(v[0], v[1]);
                self.b.ins().iadd(m, v[2])
            }
            M::Fma => self.b.ins().fma(v[0], v[1], v[2]),
            _ => return invariant(format!("`{}` on 64-bit vectors", f.name())),
        })
    }

    /// `mul` with a vector result or a dot product.
    pub(super) fn mul_vector(&mut self, args: &[ir::ExprId], rty: &Type) -> R<Value> {
        let ta = self.f.expr(args[0]).ty.clone();
        let tb = self.f.expr(args[1]).ty.clone();
        let a = self.expr(args[0])?;
        let b = self.expr(args[1])?;
        let k = rty.scalar_kind().unwrap_or(ScalarKind::Float);
        match (&ta, &tb) {
            (Type::Vector(..), Type::Vector(..)) => self.dot_any(a, b, &ta),
            (Type::Matrix(_, r, c), _) => {
                // M × v: r[i] = Σ_j M[i][j]·v[j], one dot product per row.
                let mut lanes = Vec::new();
                for i in 0..*r {
                    let row = self.mat_row(a, k, *c, i);
                    let rt = Type::vec(k, *c);
                    lanes.push(self.dot_any(row, b, &rt)?);
                }
                Ok(self.build(k, &lanes))
            }
            (_, Type::Matrix(_, r, c)) => {
                // v × M: Σ_i v[i]·M[i], accumulated row by row in order.
                let rt = Type::vec(k, *c);
                let mut acc: Option<Value> = None;
                for i in 0..*r {
                    let s = self.lane(a, &ta, i);
                    let row = self.mat_row(b, k, *c, i);
                    let sv = self.build(k, &vec![s; *c as usize]);
                    let p = self.binary(ir::BinaryOp::Mul, &rt, sv, row)?;
                    acc = Some(match acc {
                        None => p,
                        Some(x) => self.binary(ir::BinaryOp::Add, &rt, x, p)?,
                    });
                }
                acc.ok_or_else(|| JitError("empty vector-matrix product".into()))
            }
            _ => invariant("mul with unexpected shapes"),
        }
    }

    /// `dot` of any kind and width: products summed in lane order.
    pub(super) fn dot_any(&mut self, x: Value, y: Value, t: &Type) -> R<Value> {
        let k = t.scalar_kind().unwrap_or(ScalarKind::Float);
        if !is_wide(t) {
            return Ok(if k == ScalarKind::Float {
                self.dot(x, y, t)
            } else {
                self.int_dot(x, y, t)
            });
        }
        let st = Type::Scalar(k);
        let mut acc: Option<Value> = None;
        for i in 0..t.components().unwrap_or(1) {
            let a = self.lane(x, t, i);
            let b = self.lane(y, t, i);
            let p = self.binary(ir::BinaryOp::Mul, &st, a, b)?;
            acc = Some(match acc {
                None => p,
                Some(s) => self.binary(ir::BinaryOp::Add, &st, s, p)?,
            });
        }
        acc.ok_or_else(|| JitError("empty dot product".into()))
    }

    pub(super) fn min_max(
        &mut self,
        k: ScalarKind,
        x: Value,
        y: Value,
        max: bool,
        vector: bool,
    ) -> Value {
        match k {
            ScalarKind::Float | ScalarKind::Double => self.min_max_float(x, y, max, vector),
            _ if k.is_signed() && max => self.b.ins().smax(x, y),
            _ if k.is_signed() => self.b.ins().smin(x, y),
            _ if max => self.b.ins().umax(x, y),
            _ => self.b.ins().umin(x, y),
        }
    }
}
