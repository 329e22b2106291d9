//! `Interlocked*` on buffers, byte-address words and groupshared memory.

use super::*;

impl Sema<'_> {
    pub(super) fn interlocked(
        &mut self,
        cx: &mut FnCx,
        op: ir::AtomicOp,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        if args.len() != 2 && args.len() != 3 {
            self.arity(name, args, 3, span);
            return Val::Poison;
        }
        let Some((p, ty)) = self.atomic_dest(cx, name, args) else {
            return Val::Poison;
        };
        let Some(v) = self
            .value(cx, &args[1])
            .and_then(|v| self.coerce(cx, v, &ty, args[1].span))
        else {
            return Val::Poison;
        };
        let Some(old) = self.atomic_original(cx, args.get(2), &ty) else {
            return Val::Poison;
        };
        cx.emit(ir::Stmt::Atomic(op, p, v, old), span);
        Val::Void
    }

    /// `InterlockedCompareExchange(dest, compare, value, out original)` and
    /// `InterlockedCompareStore(dest, compare, value)`: `dest` becomes `value` when it equals
    /// `compare`.
    pub(super) fn interlocked_compare(
        &mut self,
        cx: &mut FnCx,
        exchange: bool,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        if !self.arity(name, args, if exchange { 4 } else { 3 }, span) {
            return Val::Poison;
        }
        let Some((p, ty)) = self.atomic_dest(cx, name, args) else {
            return Val::Poison;
        };
        self.compare_exchange(cx, p, ty, &args[1..], exchange, span)
    }

    /// The compare, value and (for an exchange) original arguments of a compare-exchange on
    /// `p`.
    pub(super) fn compare_exchange(
        &mut self,
        cx: &mut FnCx,
        p: ir::Place,
        ty: Type,
        args: &[ast::Expr],
        exchange: bool,
        span: Span,
    ) -> Val {
        let mut vals = Vec::new();
        for a in &args[..2] {
            match self
                .value(cx, a)
                .and_then(|v| self.coerce(cx, v, &ty, a.span))
            {
                Some(v) => vals.push(v),
                None => return Val::Poison,
            }
        }
        let old = if exchange {
            match self.atomic_original(cx, args.get(2), &ty) {
                Some(o) => o,
                None => return Val::Poison,
            }
        } else {
            None
        };
        cx.emit(
            ir::Stmt::AtomicCompareExchange(p, vals[0], vals[1], old),
            span,
        );
        Val::Void
    }

    /// The destination of an `Interlocked*` function: a `uint`/`int` element of a RW buffer or
    /// a texel of an integer RW texture.
    pub(super) fn atomic_dest(
        &mut self,
        cx: &mut FnCx,
        name: &ast::Ident,
        args: &[ast::Expr],
    ) -> Option<(ir::Place, Type)> {
        let dest = self.expr(cx, &args[0]);
        let (p, ty) = match dest {
            Val::Place(p, ty @ Type::Scalar(ScalarKind::Uint | ScalarKind::Int))
                if matches!(p.root, ir::PlaceRoot::Global(g)
                    if !matches!(self.module.global(g).kind, ir::GlobalKind::Static { .. })) =>
            {
                (p, ty)
            }
            // A texel of a one-component integer RWTexture2D.
            Val::Texel(g, coord, ty @ Type::Scalar(ScalarKind::Uint | ScalarKind::Int))
                if matches!(
                    self.module.global(g).kind,
                    ir::GlobalKind::Resource {
                        ty: ir::ResourceType::RwTexture2D(..)
                            | ir::ResourceType::Texture(_, _, _, true),
                        ..
                    }
                ) =>
            {
                let mut p = ir::Place::root(ir::PlaceRoot::Global(g));
                p.path.push(ir::PlaceElem::Texel(coord));
                (p, ty)
            }
            Val::Poison => return None,
            _ => {
                self.error(
                    Diagnostic::error(
                        "E0235",
                        args[0].span,
                        format!(
                            "`{}` needs a `uint` or `int` in a RW buffer, an integer RW texture or `groupshared` memory",
                            name.name
                        ),
                    )
                    .with_label("not a buffer element"),
                );
                return None;
            }
        };
        if !self.writable(&p, args[0].span) {
            return None;
        }
        Some((p, ty))
    }

    /// The `out` argument that receives an atomic's original value.
    pub(super) fn atomic_original(
        &mut self,
        cx: &mut FnCx,
        arg: Option<&ast::Expr>,
        ty: &Type,
    ) -> Option<Option<ir::Place>> {
        let old = match arg {
            None => None,
            Some(a) => match self.expr(cx, a) {
                Val::Place(o, oty) if &oty == ty => {
                    if !self.writable(&o, a.span) {
                        return None;
                    }
                    Some(o)
                }
                Val::Poison => return None,
                _ => {
                    self.error(
                        Diagnostic::error(
                            "E0237",
                            a.span,
                            format!(
                                "the original value goes to a `{}` variable",
                                self.type_str(ty)
                            ),
                        )
                        .with_label("not a variable of the element type"),
                    );
                    return None;
                }
            },
        };
        Some(old)
    }
}
