//! Conversions: HLSL's implicit and explicit casts, constructors, unification of operand types.

use super::*;

impl Sema<'_> {
    /// The common type of two value types (for `?:`), following the arithmetic conversions.
    pub(super) fn unify(&mut self, a: &Type, b: &Type, span: Span) -> Option<Type> {
        let (ka, kb) = (a.scalar_kind()?, b.scalar_kind()?);
        let (na, nb) = (a.components()?, b.components()?);
        let n = if na == 1 {
            nb
        } else if nb == 1 {
            na
        } else {
            if na != nb {
                self.truncation_warning(span);
            }
            na.min(nb)
        };
        let k = if ka == kb { ka } else { common_kind(ka, kb) };
        Some(Type::vec(k, n))
    }

    pub(super) fn truncation_warning(&mut self, span: Span) {
        self.error(
            Diagnostic::warning("W0001", span, "implicit truncation of vector type")
                .with_label("the extra components are dropped"),
        );
    }

    /// Implicit conversion of a value to `to` (splat, truncation, scalar conversion).
    pub(crate) fn coerce(
        &mut self,
        cx: &mut FnCx,
        (id, from): (ExprId, Type),
        to: &Type,
        span: Span,
    ) -> Option<ExprId> {
        self.convert(cx, (id, from), to, span, false)
    }

    pub(super) fn convert(
        &mut self,
        cx: &mut FnCx,
        (id, from): (ExprId, Type),
        to: &Type,
        span: Span,
        explicit: bool,
    ) -> Option<ExprId> {
        if &from == to {
            return Some(id);
        }
        if from.matrix_dims().is_some() || to.matrix_dims().is_some() {
            return self.convert_matrix(cx, (id, from), to, span, explicit);
        }
        let (Some(kf), Some(nf), Some(kt), Some(nt)) = (
            from.scalar_kind(),
            from.components(),
            to.scalar_kind(),
            to.components(),
        ) else {
            self.error(
                Diagnostic::error(
                    "E0220",
                    span,
                    format!(
                        "mismatched types: expected `{}`, found `{}`",
                        self.type_str(to),
                        self.type_str(&from)
                    ),
                )
                .with_label(format!("expected `{}`", self.type_str(to))),
            );
            return None;
        };
        // Shape first, then the scalar kind.
        let mut cur = (id, from.clone());
        if nf != nt {
            if nf == 1 {
                let ty = Type::vec(kf, nt);
                cur = (cx.push(ExprKind::Splat(cur.0), ty.clone(), span), ty);
            } else if nf > nt {
                if !explicit {
                    self.truncation_warning(span);
                }
                let ty = Type::vec(kf, nt);
                let pat = (0..nt).collect();
                cur = (cx.push(ExprKind::Swizzle(cur.0, pat), ty.clone(), span), ty);
            } else {
                self.error(
                    Diagnostic::error(
                        "E0220",
                        span,
                        format!(
                            "cannot convert `{}` to `{}`: vectors never grow implicitly",
                            self.type_str(&from),
                            self.type_str(to)
                        ),
                    )
                    .with_label(format!("expected `{}`", self.type_str(to))),
                );
                return None;
            }
        }
        if kf != kt {
            if kt == ScalarKind::Double {
                if let Some(v) = cx.wide_literals.get(&cur.0).copied() {
                    let lit = cx.push(
                        ExprKind::Literal(ir::Literal::Double(v)),
                        Type::Scalar(kt),
                        span,
                    );
                    cur = if nt == 1 {
                        (lit, to.clone())
                    } else {
                        (cx.push(ExprKind::Splat(lit), to.clone(), span), to.clone())
                    };
                    return Some(cur.0);
                }
            }
            if !explicit
                && kf.size() > kt.size()
                && kf.is_float() == kt.is_float()
                && kt != ScalarKind::Bool
            {
                self.error(
                    Diagnostic::warning(
                        "W0002",
                        span,
                        format!(
                            "implicit conversion from `{}` to `{}` may lose data",
                            kf.name(),
                            kt.name()
                        ),
                    )
                    .with_label(
                        "a conversion from a larger type; cast explicitly if that is intended",
                    ),
                );
            } else if !explicit && kf.is_float() && kt.is_integer() {
                self.error(
                    Diagnostic::warning(
                        "W0002",
                        span,
                        format!(
                            "implicit conversion from `float` to `{}` may lose data",
                            kt.name()
                        ),
                    )
                    .with_label("the fraction is dropped; cast explicitly if that is intended"),
                );
            }
            cur = (
                cx.push(ExprKind::Convert(cur.0), to.clone(), span),
                to.clone(),
            );
        }
        Some(cur.0)
    }

    pub(super) fn convert_matrix(
        &mut self,
        cx: &mut FnCx,
        (id, from): (ExprId, Type),
        to: &Type,
        span: Span,
        explicit: bool,
    ) -> Option<ExprId> {
        let mismatch = |s: &mut Self| {
            let (ft, tt) = (s.type_str(&from), s.type_str(to));
            s.error(
                Diagnostic::error("E0220", span, format!("cannot convert `{ft}` to `{tt}`"))
                    .with_label(format!("expected `{tt}`")),
            );
            None
        };
        match (&from, to) {
            (Type::Scalar(kf), Type::Matrix(kt, _, _)) => {
                let s = if kf != kt {
                    cx.push(ExprKind::Convert(id), Type::Scalar(*kt), span)
                } else {
                    id
                };
                Some(cx.push(ExprKind::Splat(s), to.clone(), span))
            }
            (Type::Matrix(kf, r1, c1), Type::Matrix(kt, r2, c2)) if r2 <= r1 && c2 <= c1 => {
                let mut cur = id;
                if (r1, c1) != (r2, c2) {
                    if !explicit {
                        self.truncation_warning(span);
                    }
                    cur = cx.push(
                        ExprKind::MatrixResize(cur),
                        Type::Matrix(*kf, *r2, *c2),
                        span,
                    );
                }
                if kf != kt {
                    cur = cx.push(ExprKind::Convert(cur), to.clone(), span);
                }
                Some(cur)
            }
            _ => mismatch(self),
        }
    }

    pub(super) fn construct(
        &mut self,
        cx: &mut FnCx,
        t: &ast::TypeRef,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let Some(ty) = self.resolve_type(t) else {
            for a in args {
                let _ = self.expr(cx, a);
            }
            return Val::Poison;
        };
        if matches!(ty, Type::Struct(_)) && args.len() == 1 {
            // `VertexPacked(asfloat(v))`: a functional cast, as `(VertexPacked)asfloat(v)`.
            return self.cast(cx, t, &args[0], span);
        }
        let n = match &ty {
            Type::Matrix(_, r, c) => Some(r * c),
            t => t.components(),
        };
        let (Some(k), Some(n)) = (ty.scalar_kind(), n) else {
            self.error(
                Diagnostic::error(
                    "E0232",
                    span,
                    format!("`{}` cannot be constructed with `(…)`", self.type_str(&ty)),
                )
                .with_label("use an initializer list in a declaration"),
            );
            return Val::Poison;
        };
        let mut parts = Vec::new();
        let mut count = 0u8;
        let mut ok = true;
        for a in args {
            let Some((v, vt)) = self.value(cx, a) else {
                ok = false;
                continue;
            };
            let c = vt.components().unwrap_or(1);
            count = count.saturating_add(c);
            // A constructor names its type: its conversions are explicit (no W0002), as DXC.
            match self.convert(cx, (v, vt), &Type::vec(k, c), a.span, true) {
                Some(v) => parts.push(v),
                None => ok = false,
            }
        }
        if !ok {
            return Val::Poison;
        }
        if count != n {
            self.error(
                Diagnostic::error(
                    "E0233",
                    span,
                    format!(
                        "`{}` needs {n} component{}, found {count}",
                        self.type_str(&ty),
                        if n == 1 { "" } else { "s" }
                    ),
                )
                .with_label("wrong number of components"),
            );
            return Val::Poison;
        }
        if parts.len() == 1 {
            return Val::Value(parts[0], ty);
        }
        Val::Value(cx.push(ExprKind::Compose(parts), ty.clone(), span), ty)
    }

    pub(super) fn cast(
        &mut self,
        cx: &mut FnCx,
        t: &ast::TypeRef,
        a: &ast::Expr,
        span: Span,
    ) -> Val {
        let Some(ty) = self.resolve_type(t) else {
            let _ = self.expr(cx, a);
            return Val::Poison;
        };
        if self.hit_object.is_some() && self.holds_hit_object(&ty) {
            let _ = self.expr(cx, a);
            self.error(
                Diagnostic::error(
                    "E0232",
                    span,
                    format!("`{}` cannot be made by a cast", self.type_str(&ty)),
                )
                .with_label("a hit object comes from a static function")
                .with_note("use dx::HitObject::TraceRay, MakeMiss, MakeNop or FromRayQuery, or declare one (a NOP)"),
            );
            return Val::Poison;
        }
        let Some(v) = self.value(cx, a) else {
            return Val::Poison;
        };
        if matches!(ty, Type::Struct(_) | Type::Array(..)) && v.1.components() == Some(1) {
            // `(S)0`: every scalar of the struct gets the value.
            let t = cx.temp(ty.clone());
            let root = ir::Place::root(ir::PlaceRoot::Local(t));
            for (leaf, lty) in crate::stmt::leaves(&self.module, cx, root.clone(), &ty) {
                let c = cx.clone_expr(v.0);
                let Some(x) = self.convert(cx, (c, v.1.clone()), &lty, span, true) else {
                    return Val::Poison;
                };
                cx.emit(ir::Stmt::Store(leaf, x), span);
            }
            return Val::Place(root, ty);
        }
        if let (Type::Struct(_), Some(n)) = (&ty, v.1.components()) {
            // `(S)float4(…)`: a vector fills the struct's scalars in order, as in DXC; the
            // counts must agree.
            let t = cx.temp(ty.clone());
            let root = ir::Place::root(ir::PlaceRoot::Local(t));
            let leaves = crate::stmt::leaves(&self.module, cx, root.clone(), &ty);
            let widths: Option<Vec<u8>> = leaves.iter().map(|(_, lt)| lt.components()).collect();
            let total: u32 = widths.iter().flatten().map(|w| *w as u32).sum();
            if widths.is_none() || total != n as u32 {
                self.error(
                    Diagnostic::error(
                        "E0233",
                        span,
                        format!(
                            "`{}` has {total} scalars; a `{}` cannot fill it",
                            self.type_str(&ty),
                            self.type_str(&v.1)
                        ),
                    )
                    .with_label("the value's components must match the struct's scalars"),
                );
                return Val::Poison;
            }
            let k = v.1.scalar_kind().unwrap_or(ScalarKind::Float);
            let mut at = 0u8;
            for ((leaf, lty), w) in leaves.into_iter().zip(widths.unwrap_or_default()) {
                let c = cx.clone_expr(v.0);
                let lanes: Vec<u8> = (at..at + w).collect();
                at += w;
                let part = cx.push(ExprKind::Swizzle(c, lanes), Type::vec(k, w), span);
                let Some(x) = self.convert(cx, (part, Type::vec(k, w)), &lty, span, true) else {
                    return Val::Poison;
                };
                cx.emit(ir::Stmt::Store(leaf, x), span);
            }
            return Val::Place(root, ty);
        }
        if !ty.is_value() {
            self.error(
                Diagnostic::error(
                    "E0211",
                    span,
                    format!("casts to `{}` are not supported yet", self.type_str(&ty)),
                )
                .with_label("only scalar and vector casts, and `(Struct)scalar`"),
            );
            return Val::Poison;
        }
        match self.convert(cx, v, &ty, span, true) {
            Some(id) => Val::Value(id, ty),
            None => Val::Poison,
        }
    }
}
