//! The math intrinsics: overloads, `mul`, `select`/`and`/`or`, out-parameter forms, 64-bit math.

use super::*;

pub(super) fn math_fn(name: &str) -> Option<MathFn> {
    // Internal helpers (`$…`) cannot be named from HLSL.
    MathFn::ALL
        .iter()
        .copied()
        .find(|f| f.name() == name && !name.starts_with('$'))
}

/// HLSL intrinsics the project recognises but does not implement, with the reason.
pub(super) fn unsupported_intrinsic(name: &str) -> Option<&'static str> {
    const DERIVATIVES: &[&str] = &[
        "ddx",
        "ddy",
        "ddx_coarse",
        "ddx_fine",
        "ddy_coarse",
        "ddy_fine",
        "fwidth",
        "clip",
        "EvaluateAttributeAtSample",
        "EvaluateAttributeCentroid",
        "EvaluateAttributeSnapped",
        "GetRenderTargetSampleCount",
        "GetRenderTargetSamplePosition",
    ];
    if DERIVATIVES.contains(&name) {
        return Some("derivatives and pixel-shader intrinsics need quads of pixel-shader invocations: ray-tracing shaders have none, and compute-shader derivatives (SM 6.6) are not simulated");
    }
    if matches!(name, "errorf" | "abort") {
        return Some("only `printf` is supported: a shader cannot stop the dispatch itself");
    }
    None
}

impl Sema<'_> {
    pub(super) fn math(
        &mut self,
        cx: &mut FnCx,
        f: MathFn,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        if matches!(f, MathFn::Mul | MathFn::Transpose | MathFn::Determinant) {
            return self.mul_transpose(cx, f, name, args, span);
        }
        if matches!(f, MathFn::Frexp | MathFn::FrexpExponent) {
            return self.out_math(cx, Special::Frexp, name, args, span);
        }
        let (class, arity) = classify(f);
        if !self.arity(name, args, arity, span) {
            return Val::Poison;
        }
        let Some(vals) = self.values(cx, args) else {
            return Val::Poison;
        };
        // The common shape and kind of the operands (refract's eta is a scalar on its own).
        let shaped = if class == Class::Refract {
            &vals[..2]
        } else {
            &vals[..]
        };
        let mut ty = shaped[0].1.clone();
        for v in &shaped[1..] {
            let (Some(ka), Some(kb), Some(na), Some(nb)) = (
                ty.scalar_kind(),
                v.1.scalar_kind(),
                ty.components(),
                v.1.components(),
            ) else {
                return Val::Poison;
            };
            let k = crate::expr::common_kind(ka, kb);
            let n = if na == 1 {
                nb
            } else if nb == 1 {
                na
            } else {
                na.min(nb)
            };
            ty = Type::vec(k, n);
        }
        let n = ty.components().unwrap_or(1);
        let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
        let int_k = if k == ScalarKind::Bool {
            ScalarKind::Int
        } else {
            k
        };
        if k.is_64bit() && matches!(class, Class::As(_) | Class::ToHalf | Class::FromHalf) {
            self.error(
                Diagnostic::error(
                    "E0211",
                    span,
                    format!("`{}` on 64-bit operands is not supported yet", f.name()),
                )
                .with_label(format!("found `{}`", self.type_str(&ty)))
                .with_note(if matches!(class, Class::As(_)) {
                    "`asuint(d, out lo, out hi)` splits a double and `asdouble(lo, hi)` joins one"
                } else {
                    "convert to a 32-bit type first"
                }),
            );
            return Val::Poison;
        }
        let (operand, result) = match class {
            Class::Float | Class::Length | Class::Cross | Class::Refract => {
                let t = Type::vec(ScalarKind::Float, n);
                let r = if class == Class::Length {
                    Type::FLOAT
                } else {
                    t.clone()
                };
                (t, r)
            }
            Class::Numeric => (Type::vec(int_k, n), Type::vec(int_k, n)),
            Class::Sign => (Type::vec(int_k, n), Type::vec(ScalarKind::Int, n)),
            Class::Dot => (Type::vec(int_k, n), Type::Scalar(int_k)),
            Class::Test => (
                Type::vec(ScalarKind::Float, n),
                Type::vec(ScalarKind::Bool, n),
            ),
            Class::Reduce => (ty.clone(), Type::BOOL),
            Class::Bits => {
                if k == ScalarKind::Float {
                    self.error(
                        Diagnostic::error(
                            "E0236",
                            span,
                            format!("`{}` needs integer operands", f.name()),
                        )
                        .with_label(format!("found `{}`", self.type_str(&ty))),
                    );
                    return Val::Poison;
                }
                // `reversebits` keeps a 64-bit operand's width; counts and positions are uint.
                let out = if f == MathFn::Reversebits && k.is_64bit() {
                    ScalarKind::Uint64
                } else {
                    ScalarKind::Uint
                };
                (Type::vec(int_k, n), Type::vec(out, n))
            }
            Class::As(to) => (ty.clone(), Type::vec(to, n)),
            Class::ToHalf => (
                Type::vec(ScalarKind::Float, n),
                Type::vec(ScalarKind::Uint, n),
            ),
            Class::FromHalf => (
                Type::vec(ScalarKind::Uint, n),
                Type::vec(ScalarKind::Float, n),
            ),
        };
        if class == Class::Cross && n != 3 {
            self.error(
                Diagnostic::error("E0236", span, "`cross` needs two `float3` operands")
                    .with_label(format!("found `{}`", self.type_str(&ty))),
            );
            return Val::Poison;
        }
        let mut ids = Vec::new();
        for (i, (v, a)) in vals.into_iter().zip(args).enumerate() {
            let want = if class == Class::Refract && i == 2 {
                Type::FLOAT
            } else {
                operand.clone()
            };
            match self.coerce(cx, v, &want, a.span) {
                Some(id) => ids.push(id),
                None => return Val::Poison,
            }
        }
        Val::Value(
            cx.push(ExprKind::Math(f, ids), result.clone(), span),
            result,
        )
    }

    /// `mul` by operand shapes (fact sheet §9.5) and `transpose`.
    pub(super) fn mul_transpose(
        &mut self,
        cx: &mut FnCx,
        f: MathFn,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let want = if f == MathFn::Mul { 2 } else { 1 };
        if !self.arity(name, args, want, span) {
            return Val::Poison;
        }
        let Some(mut vals) = self.values(cx, args) else {
            return Val::Poison;
        };
        let k = |t: &Type| t.scalar_kind().unwrap_or(ScalarKind::Float);
        let kind = vals
            .iter()
            .map(|v| k(&v.1))
            .fold(ScalarKind::Int, crate::expr::common_kind);
        let re = |t: &Type| match t {
            Type::Matrix(_, r, c) => Type::Matrix(kind, *r, *c),
            t => Type::vec(kind, t.components().unwrap_or(1)),
        };
        if f == MathFn::Determinant {
            let ty = vals[0].1.clone();
            match ty.matrix_dims() {
                Some((r, c)) if r == c && k(&ty) == ScalarKind::Float => {
                    let v = vals.pop().expect("one argument");
                    return Val::Value(
                        cx.push(ExprKind::Math(f, vec![v.0]), Type::FLOAT, span),
                        Type::FLOAT,
                    );
                }
                _ => {
                    self.error(
                        Diagnostic::error(
                            "E0236",
                            span,
                            "`determinant` needs a square float matrix",
                        )
                        .with_label(format!("found `{}`", self.type_str(&ty))),
                    );
                    return Val::Poison;
                }
            }
        }
        if f == MathFn::Transpose {
            let Some((r, c)) = vals[0].1.matrix_dims() else {
                self.error(
                    Diagnostic::error("E0236", span, "`transpose` needs a matrix")
                        .with_label(format!("found `{}`", self.type_str(&vals[0].1))),
                );
                return Val::Poison;
            };
            let ty = vals[0].1.clone();
            let rt = Type::Matrix(k(&ty), c, r);
            let v = vals.pop().expect("one argument");
            return Val::Value(cx.push(ExprKind::Math(f, vec![v.0]), rt.clone(), span), rt);
        }
        let (a, b) = (vals[0].clone(), vals[1].clone());
        let (ta, tb) = (re(&a.1), re(&b.1));
        let result = match (&ta, &tb) {
            // A scalar scales the other operand.
            (Type::Scalar(_), t) | (t, Type::Scalar(_)) => {
                let t = t.clone();
                let (Some(x), Some(y)) = (
                    self.coerce(cx, a, &t, args[0].span),
                    self.coerce(cx, b, &t, args[1].span),
                ) else {
                    return Val::Poison;
                };
                return Val::Value(
                    cx.push(ExprKind::Binary(ir::BinaryOp::Mul, x, y), t.clone(), span),
                    t,
                );
            }
            (Type::Vector(_, n), Type::Vector(_, m)) if n == m => Type::Scalar(kind),
            (Type::Vector(_, n), Type::Matrix(_, r, c)) if n == r => Type::vec(kind, *c),
            (Type::Matrix(_, r, c), Type::Vector(_, n)) if c == n => Type::vec(kind, *r),
            (Type::Matrix(_, r, k1), Type::Matrix(_, k2, c)) if k1 == k2 => {
                Type::Matrix(kind, *r, *c)
            }
            _ => {
                let (sa, sb) = (self.type_str(&a.1), self.type_str(&b.1));
                self.error(
                    Diagnostic::error(
                        "E0236",
                        span,
                        format!("`mul` cannot multiply `{sa}` by `{sb}`"),
                    )
                    .with_label("the inner dimensions must agree"),
                );
                return Val::Poison;
            }
        };
        let (Some(x), Some(y)) = (
            self.coerce(cx, a, &ta, args[0].span),
            self.coerce(cx, b, &tb, args[1].span),
        ) else {
            return Val::Poison;
        };
        Val::Value(
            cx.push(ExprKind::Math(f, vec![x, y]), result.clone(), span),
            result,
        )
    }

    /// `select(c, a, b)`, `and(a, b)`, `or(a, b)`: the componentwise forms of `?:`, `&&`, `||`.
    pub(super) fn select_and_or(
        &mut self,
        cx: &mut FnCx,
        which: Special,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let want = if which == Special::Select { 3 } else { 2 };
        if !self.arity(name, args, want, span) {
            return Val::Poison;
        }
        let Some(vals) = self.values(cx, args) else {
            return Val::Poison;
        };
        let n = vals
            .iter()
            .filter_map(|v| v.1.components())
            .max()
            .unwrap_or(1);
        let bool_t = Type::vec(ScalarKind::Bool, n);
        if which == Special::Select {
            let (c, a, b) = (vals[0].clone(), vals[1].clone(), vals[2].clone());
            let kind = match (a.1.scalar_kind(), b.1.scalar_kind()) {
                (Some(x), Some(y)) if x == y => x,
                (Some(x), Some(y)) => crate::expr::common_kind(x, y),
                _ => ScalarKind::Int,
            };
            let t = Type::vec(kind, n);
            let (Some(c), Some(a), Some(b)) = (
                self.coerce(cx, c, &bool_t, args[0].span),
                self.coerce(cx, a, &t, args[1].span),
                self.coerce(cx, b, &t, args[2].span),
            ) else {
                return Val::Poison;
            };
            return Val::Value(cx.push(ExprKind::Select(c, a, b), t.clone(), span), t);
        }
        let op = if which == Special::And {
            ir::BinaryOp::LogicalAnd
        } else {
            ir::BinaryOp::LogicalOr
        };
        let (a, b) = (vals[0].clone(), vals[1].clone());
        let (Some(a), Some(b)) = (
            self.coerce(cx, a, &bool_t, args[0].span),
            self.coerce(cx, b, &bool_t, args[1].span),
        ) else {
            return Val::Poison;
        };
        Val::Value(
            cx.push(ExprKind::Binary(op, a, b), bool_t.clone(), span),
            bool_t,
        )
    }
}

/// Names of the math intrinsics sema knows (for `spec/hlsl-subset.md`).
pub fn math_intrinsics() -> impl Iterator<Item = &'static str> {
    MathFn::ALL
        .iter()
        .map(|f| f.name())
        .filter(|n| !n.starts_with('$'))
        .chain(["sincos", "modf"])
}

impl Sema<'_> {
    /// Stores `value` (a uint) into the `out` argument `arg`.
    /// `sincos(x, out s, out c)`, `modf(x, out ip)` and `frexp(x, out e)`: `x` is evaluated
    /// once; the out arguments are written in order.
    pub(super) fn out_math(
        &mut self,
        cx: &mut FnCx,
        which: Special,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let want = if which == Special::Sincos { 3 } else { 2 };
        if !self.arity(name, args, want, span) {
            return Val::Poison;
        }
        let Some(x) = self.value(cx, &args[0]) else {
            return Val::Poison;
        };
        let Some(n) = x.1.components().filter(|_| x.1.matrix_dims().is_none()) else {
            self.error(
                Diagnostic::error(
                    "E0220",
                    args[0].span,
                    format!("`{}` takes a float scalar or vector", name.name),
                )
                .with_label(format!("found `{}`", self.type_str(&x.1))),
            );
            return Val::Poison;
        };
        let ty = Type::vec(ScalarKind::Float, n);
        let Some(x) = self.coerce(cx, x, &ty, args[0].span) else {
            return Val::Poison;
        };
        let t = ir::Place::root(ir::PlaceRoot::Local(cx.temp(ty.clone())));
        cx.emit(ir::Stmt::Store(t.clone(), x), span);
        let math = |cx: &mut FnCx, f: MathFn| {
            let l = cx.push(ExprKind::Load(t.clone()), ty.clone(), span);
            cx.push(ExprKind::Math(f, vec![l]), ty.clone(), span)
        };
        match which {
            Special::Sincos => {
                let s = math(cx, MathFn::Sin);
                if !self.store_out_value(cx, &args[1], (s, ty.clone()), span) {
                    return Val::Poison;
                }
                let c = math(cx, MathFn::Cos);
                if !self.store_out_value(cx, &args[2], (c, ty), span) {
                    return Val::Poison;
                }
                Val::Void
            }
            Special::Modf => {
                let ip = math(cx, MathFn::Trunc);
                if !self.store_out_value(cx, &args[1], (ip, ty.clone()), span) {
                    return Val::Poison;
                }
                let l = cx.push(ExprKind::Load(t.clone()), ty.clone(), span);
                let tr = math(cx, MathFn::Trunc);
                let r = cx.push(ExprKind::Binary(ir::BinaryOp::Sub, l, tr), ty.clone(), span);
                Val::Value(r, ty)
            }
            _ => {
                let e = math(cx, MathFn::FrexpExponent);
                if !self.store_out_value(cx, &args[1], (e, ty.clone()), span) {
                    return Val::Poison;
                }
                let m = math(cx, MathFn::Frexp);
                Val::Value(m, ty)
            }
        }
    }

    pub(super) fn store_out(
        &mut self,
        cx: &mut FnCx,
        arg: &ast::Expr,
        value: ir::ExprId,
        span: Span,
    ) -> bool {
        self.store_out_value(cx, arg, (value, Type::UINT), span)
    }

    /// `fma(a, b, c)` (double scalars and vectors), `asdouble(lo, hi)` and
    /// `asuint(d, out lo, out hi)`.
    pub(super) fn double_math(
        &mut self,
        cx: &mut FnCx,
        which: Special,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let want = if which == Special::Asdouble { 2 } else { 3 };
        if !self.arity(name, args, want, span) {
            return Val::Poison;
        }
        let double = Type::Scalar(ScalarKind::Double);
        let u64t = Type::Scalar(ScalarKind::Uint64);
        let scalar = |s: &mut Self, cx: &mut FnCx, a: &ast::Expr, to: &Type| {
            let v = s.value(cx, a)?;
            if v.1.components() != Some(1) || v.1.matrix_dims().is_some() {
                s.error(
                    Diagnostic::error(
                        "E0211",
                        a.span,
                        format!("`{}` on vectors is not supported yet", name.name),
                    )
                    .with_label(format!("found `{}`", s.type_str(&v.1)))
                    .with_note("vectors of 64-bit types are not supported; call it per component"),
                );
                return None;
            }
            s.coerce(cx, v, to, a.span)
        };
        match which {
            Special::Fma => {
                // Componentwise on double vectors (the widest argument's width; scalars
                // splat), each lane rounded once.
                let mut vals = Vec::new();
                for a in args {
                    match self.value(cx, a) {
                        Some(v) => vals.push((v, a.span)),
                        None => return Val::Poison,
                    }
                }
                if let Some(((_, t), sp)) =
                    vals.iter().find(|((_, t), _)| t.matrix_dims().is_some())
                {
                    self.error(
                        Diagnostic::error("E0211", *sp, "`fma` on matrices is not supported yet")
                            .with_label(format!("found `{}`", self.type_str(t))),
                    );
                    return Val::Poison;
                }
                let n = vals
                    .iter()
                    .filter_map(|((_, t), _)| t.components())
                    .max()
                    .unwrap_or(1);
                let ty = Type::vec(ScalarKind::Double, n);
                let mut ids = Vec::new();
                for (v, sp) in vals {
                    match self.coerce(cx, v, &ty, sp) {
                        Some(id) => ids.push(id),
                        None => return Val::Poison,
                    }
                }
                Val::Value(
                    cx.push(ExprKind::Math(MathFn::Fma, ids), ty.clone(), span),
                    ty,
                )
            }
            Special::Asdouble => {
                let (Some(lo), Some(hi)) = (
                    scalar(self, cx, &args[0], &Type::UINT),
                    scalar(self, cx, &args[1], &Type::UINT),
                ) else {
                    return Val::Poison;
                };
                let lo = cx.push(ExprKind::Convert(lo), u64t.clone(), span);
                let hi = cx.push(ExprKind::Convert(hi), u64t.clone(), span);
                let k32 = cx.push(
                    ExprKind::Literal(ir::Literal::Uint64(32)),
                    u64t.clone(),
                    span,
                );
                let hi = cx.push(
                    ExprKind::Binary(ir::BinaryOp::Shl, hi, k32),
                    u64t.clone(),
                    span,
                );
                let bits = cx.push(ExprKind::Binary(ir::BinaryOp::Or, hi, lo), u64t, span);
                Val::Value(
                    cx.push(
                        ExprKind::Math(MathFn::Asfloat, vec![bits]),
                        double.clone(),
                        span,
                    ),
                    double,
                )
            }
            _ => {
                let Some(d) = scalar(self, cx, &args[0], &double) else {
                    return Val::Poison;
                };
                let bits = cx.push(ExprKind::Math(MathFn::Asuint, vec![d]), u64t.clone(), span);
                let t = ir::Place::root(ir::PlaceRoot::Local(cx.temp(u64t.clone())));
                cx.emit(ir::Stmt::Store(t.clone(), bits), span);
                let b = cx.push(ExprKind::Load(t.clone()), u64t.clone(), span);
                let lo = cx.push(ExprKind::Convert(b), Type::UINT, span);
                if !self.store_out_value(cx, &args[1], (lo, Type::UINT), span) {
                    return Val::Poison;
                }
                let b = cx.push(ExprKind::Load(t), u64t.clone(), span);
                let k32 = cx.push(
                    ExprKind::Literal(ir::Literal::Uint64(32)),
                    u64t.clone(),
                    span,
                );
                let hi = cx.push(ExprKind::Binary(ir::BinaryOp::Shr, b, k32), u64t, span);
                let hi = cx.push(ExprKind::Convert(hi), Type::UINT, span);
                if !self.store_out_value(cx, &args[2], (hi, Type::UINT), span) {
                    return Val::Poison;
                }
                Val::Void
            }
        }
    }

    pub(super) fn store_out_value(
        &mut self,
        cx: &mut FnCx,
        arg: &ast::Expr,
        value: (ir::ExprId, Type),
        span: Span,
    ) -> bool {
        let Val::Place(p, ty) = self.expr(cx, arg) else {
            self.error(
                Diagnostic::error(
                    "E0237",
                    arg.span,
                    "this argument is `out`: it must be a variable",
                )
                .with_label("not a variable"),
            );
            return false;
        };
        if !self.writable(&p, arg.span) {
            return false;
        }
        let Some(v) = self.coerce(cx, value, &ty, arg.span) else {
            return false;
        };
        cx.emit(ir::Stmt::Store(p, v), span);
        true
    }
}
