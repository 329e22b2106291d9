//! Unary and binary operators, and the short-circuit forms of HLSL 2021.

use super::*;

pub(super) fn rank(k: ScalarKind) -> u8 {
    match k {
        ScalarKind::Bool | ScalarKind::Int => 1,
        ScalarKind::Uint => 2,
        ScalarKind::Int64 => 3,
        ScalarKind::Uint64 => 4,
        ScalarKind::Float => 5,
        ScalarKind::Double => 6,
    }
}

/// The usual arithmetic conversions of C: bool and int → int, with uint → uint, then int64_t,
/// uint64_t, float, double.
pub(crate) fn common_kind(a: ScalarKind, b: ScalarKind) -> ScalarKind {
    let k = if rank(a) >= rank(b) { a } else { b };
    if k == ScalarKind::Bool {
        ScalarKind::Int
    } else {
        k
    }
}

pub(super) fn binop(op: ast::BinOp) -> ir::BinaryOp {
    use ast::BinOp as A;
    use ir::BinaryOp as B;
    match op {
        A::Add => B::Add,
        A::Sub => B::Sub,
        A::Mul => B::Mul,
        A::Div => B::Div,
        A::Rem => B::Rem,
        A::Shl => B::Shl,
        A::Shr => B::Shr,
        A::BitAnd => B::And,
        A::BitOr => B::Or,
        A::BitXor => B::Xor,
        A::LogAnd => B::LogicalAnd,
        A::LogOr => B::LogicalOr,
        A::Eq => B::Eq,
        A::Ne => B::Ne,
        A::Lt => B::Lt,
        A::Gt => B::Gt,
        A::Le => B::Le,
        A::Ge => B::Ge,
    }
}

impl Sema<'_> {
    /// `a && b` / `a || b`. When `b` needs statements (calls, side effects), it runs only when
    /// `a` does not decide the result (HLSL 2021 short-circuit); a pure `b` stays one expression.
    pub(super) fn short_circuit(
        &mut self,
        cx: &mut FnCx,
        and: bool,
        a: &ast::Expr,
        b: &ast::Expr,
        span: Span,
    ) -> Val {
        let va = self.value(cx, a);
        let (vb, block) = self.value_in_block(cx, b);
        let (Some(va), Some(vb)) = (va, vb) else {
            return Val::Poison;
        };
        let op = if and {
            ir::BinaryOp::LogicalAnd
        } else {
            ir::BinaryOp::LogicalOr
        };
        if block.is_empty() {
            return match self.binary(cx, op, va, vb, span) {
                Some((id, ty)) => Val::Value(id, ty),
                None => Val::Poison,
            };
        }
        if va.1.components() != Some(1) || vb.1.components() != Some(1) {
            self.error(
                Diagnostic::error(
                    "E0222",
                    span,
                    "`&&` and `||` need scalar operands (HLSL 2021); use `and()`/`or()` for vectors",
                )
                .with_label("vector operand"),
            );
            return Val::Poison;
        }
        let Some(ca) = self.coerce(cx, va, &Type::BOOL, span) else {
            return Val::Poison;
        };
        let t = ir::Place::root(ir::PlaceRoot::Local(cx.temp(Type::BOOL)));
        cx.emit(ir::Stmt::Store(t.clone(), ca), span);
        cx.blocks.push(block);
        if let Some(cb) = self.coerce(cx, vb, &Type::BOOL, span) {
            cx.emit(ir::Stmt::Store(t.clone(), cb), span);
        }
        let block = cx.blocks.pop().unwrap_or_default();
        let cond = cx.push(ExprKind::Load(t.clone()), Type::BOOL, span);
        let stmt = if and {
            ir::Stmt::If(cond, block, Vec::new())
        } else {
            ir::Stmt::If(cond, Vec::new(), block)
        };
        cx.emit(stmt, span);
        Val::Place(t, Type::BOOL)
    }

    pub(super) fn unary(&mut self, cx: &mut FnCx, op: ast::UnOp, a: &ast::Expr, span: Span) -> Val {
        use ast::UnOp as U;
        match op {
            U::PreInc | U::PreDec | U::PostInc | U::PostDec => {
                let add = matches!(op, U::PreInc | U::PostInc);
                let target = self.expr(cx, a);
                if let Val::Bits(p, b) = target {
                    // `flags.count++`: read, add one, write back; the value as for a variable.
                    let pc = cx.clone_place(&p);
                    let (old, ty) = self.read_bits(cx, pc, b, span);
                    let one = cx.push(ExprKind::Literal(ir::Literal::Int(1)), Type::INT, span);
                    let bop = if add {
                        ir::BinaryOp::Add
                    } else {
                        ir::BinaryOp::Sub
                    };
                    let Some(new) = self.binary(cx, bop, (old, ty.clone()), (one, Type::INT), span)
                    else {
                        return Val::Poison;
                    };
                    let Some(newu) = self.coerce(cx, new, &Type::UINT, span) else {
                        return Val::Poison;
                    };
                    let pc = cx.clone_place(&p);
                    self.write_bits(cx, pc, b, newu, span);
                    if matches!(op, U::PostInc | U::PostDec) {
                        return Val::Value(old, ty);
                    }
                    return Val::Bits(p, b);
                }
                let Val::Place(p, ty) = target else {
                    if !matches!(target, Val::Poison) {
                        self.error(
                            Diagnostic::error("E0226", a.span, "cannot increment this expression")
                                .with_label("not a variable"),
                        );
                    }
                    return Val::Poison;
                };
                if !self.writable(&p, a.span) || !ty.is_value() {
                    return Val::Poison;
                }
                let old = {
                    let pc = cx.clone_place(&p);
                    cx.push(ExprKind::Load(pc), ty.clone(), span)
                };
                let k = ty.scalar_kind().unwrap_or(ScalarKind::Int);
                let one = match k {
                    ScalarKind::Float => ir::Literal::Float(1.0),
                    ScalarKind::Uint => ir::Literal::Uint(1),
                    ScalarKind::Int64 => ir::Literal::Int64(1),
                    ScalarKind::Uint64 => ir::Literal::Uint64(1),
                    ScalarKind::Double => ir::Literal::Double(1.0),
                    _ => ir::Literal::Int(1),
                };
                let one_ty = Type::Scalar(if k == ScalarKind::Bool {
                    ScalarKind::Int
                } else {
                    k
                });
                let one = cx.push(ExprKind::Literal(one), one_ty.clone(), span);
                let bop = if add {
                    ir::BinaryOp::Add
                } else {
                    ir::BinaryOp::Sub
                };
                let Some(new) = self.binary(cx, bop, (old, ty.clone()), (one, one_ty), span) else {
                    return Val::Poison;
                };
                let Some(new) = self.coerce(cx, new, &ty, span) else {
                    return Val::Poison;
                };
                if matches!(op, U::PostInc | U::PostDec) {
                    // The value of `x++` is the old value: keep it in a temporary.
                    let t = cx.temp(ty.clone());
                    let old = {
                        let pc = cx.clone_place(&p);
                        cx.push(ExprKind::Load(pc), ty.clone(), span)
                    };
                    cx.emit(
                        ir::Stmt::Store(ir::Place::root(ir::PlaceRoot::Local(t)), old),
                        span,
                    );
                    cx.emit(ir::Stmt::Store(p, new), span);
                    Val::Place(ir::Place::root(ir::PlaceRoot::Local(t)), ty)
                } else {
                    let pc = cx.clone_place(&p);
                    cx.emit(ir::Stmt::Store(p, new), span);
                    Val::Place(pc, ty)
                }
            }
            U::Plus => self.expr(cx, a),
            U::Neg | U::Not | U::BitNot => {
                let va = self.expr(cx, a);
                let symbol = match op {
                    U::Neg => "-",
                    U::Not => "!",
                    _ => "~",
                };
                if let Some(v) = self.struct_operator(cx, &va, symbol, &[], span) {
                    return v;
                }
                let Some((v, ty)) = self.use_value(cx, va, a.span) else {
                    return Val::Poison;
                };
                let k = ty.scalar_kind().unwrap_or(ScalarKind::Int);
                if let Type::Matrix(..) = ty {
                    if op != U::Neg {
                        self.error(
                            Diagnostic::error("E0221", span, "only `-` applies to matrices")
                                .with_label(format!("found `{}`", self.type_str(&ty))),
                        );
                        return Val::Poison;
                    }
                    return Val::Value(
                        cx.push(ExprKind::Unary(ir::UnaryOp::Neg, v), ty.clone(), span),
                        ty,
                    );
                }
                let n = ty.components().unwrap_or(1);
                let (op, rt) = match op {
                    U::Neg => (
                        ir::UnaryOp::Neg,
                        Type::vec(
                            if k == ScalarKind::Bool {
                                ScalarKind::Int
                            } else {
                                k
                            },
                            n,
                        ),
                    ),
                    U::Not => (ir::UnaryOp::Not, Type::vec(ScalarKind::Bool, n)),
                    _ => {
                        if k.is_float() {
                            self.error(
                                Diagnostic::error("E0221", span, "`~` needs an integer operand")
                                    .with_label(format!("found `{}`", self.type_str(&ty))),
                            );
                            return Val::Poison;
                        }
                        (
                            ir::UnaryOp::BitNot,
                            Type::vec(
                                if k == ScalarKind::Bool {
                                    ScalarKind::Int
                                } else {
                                    k
                                },
                                n,
                            ),
                        )
                    }
                };
                let Some(v) = self.coerce(cx, (v, ty), &rt, span) else {
                    return Val::Poison;
                };
                let wide = cx.wide_literals.get(&v).copied();
                let id = cx.push(ExprKind::Unary(op, v), rt.clone(), span);
                if let (Some(w), ir::UnaryOp::Neg) = (wide, op) {
                    cx.wide_literals.insert(id, -w);
                }
                Val::Value(id, rt)
            }
        }
    }

    /// Types and lowers a binary operator with HLSL's conversions.
    pub(crate) fn binary(
        &mut self,
        cx: &mut FnCx,
        op: ir::BinaryOp,
        a: (ExprId, Type),
        b: (ExprId, Type),
        span: Span,
    ) -> Option<(ExprId, Type)> {
        use ir::BinaryOp as B;
        if a.1.matrix_dims().is_some() || b.1.matrix_dims().is_some() {
            // Matrix arithmetic is componentwise (`M1 * M2` is not a matrix product).
            let dims =
                a.1.matrix_dims()
                    .or(b.1.matrix_dims())
                    .expect("one is a matrix");
            let ok_shape = |t: &Type| {
                t.matrix_dims().is_none_or(|d| d == dims) && t.matrix_dims().is_some()
                    || t.components() == Some(1)
            };
            let arith = matches!(op, B::Add | B::Sub | B::Mul | B::Div | B::Rem);
            if !arith || !ok_shape(&a.1) || !ok_shape(&b.1) {
                let (ta, tb) = (self.type_str(&a.1), self.type_str(&b.1));
                self.error(
                    Diagnostic::error(
                        "E0221",
                        span,
                        format!(
                            "operator `{}` cannot be applied to `{ta}` and `{tb}`",
                            op.name()
                        ),
                    )
                    .with_label(
                        "matrices take + - * / % with a matrix of the same shape or a scalar",
                    ),
                );
                return None;
            }
            let k = common_kind(a.1.scalar_kind()?, b.1.scalar_kind()?);
            let t = Type::Matrix(k, dims.0, dims.1);
            let x = self.coerce(cx, a, &t, span)?;
            let y = self.coerce(cx, b, &t, span)?;
            return Some((cx.push(ExprKind::Binary(op, x, y), t.clone(), span), t));
        }
        let (Some(ka), Some(kb), Some(na), Some(nb)) = (
            a.1.scalar_kind(),
            b.1.scalar_kind(),
            a.1.components(),
            b.1.components(),
        ) else {
            let bad = if a.1.is_value() { &b.1 } else { &a.1 };
            self.error(
                Diagnostic::error(
                    "E0221",
                    span,
                    format!(
                        "operator `{}` cannot be applied to `{}`",
                        op.name(),
                        self.type_str(bad)
                    ),
                )
                .with_label("needs scalar or vector operands"),
            );
            return None;
        };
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
        let (operand_kind, result_kind) = match op {
            B::LogicalAnd | B::LogicalOr => {
                if n != 1 {
                    self.error(
                        Diagnostic::error(
                            "E0222",
                            span,
                            "`&&` and `||` need scalar operands (HLSL 2021); use `and()`/`or()` for vectors",
                        )
                        .with_label("vector operand"),
                    );
                    return None;
                }
                (ScalarKind::Bool, ScalarKind::Bool)
            }
            B::Eq | B::Ne | B::Lt | B::Le | B::Gt | B::Ge => {
                (common_kind(ka, kb), ScalarKind::Bool)
            }
            B::And | B::Or | B::Xor | B::Shl | B::Shr => {
                if ka.is_float() || kb.is_float() {
                    self.error(
                        Diagnostic::error(
                            "E0221",
                            span,
                            format!("operator `{}` needs integer operands", op.name()),
                        )
                        .with_label("float operand"),
                    );
                    return None;
                }
                // Shifts keep the left operand's type, as in C.
                let k = if matches!(op, B::Shl | B::Shr) {
                    common_kind(ka, ka)
                } else {
                    common_kind(ka, kb)
                };
                (k, k)
            }
            _ => {
                let k = common_kind(ka, kb);
                (k, k)
            }
        };
        let ot = Type::vec(operand_kind, n);
        let a = self.coerce(cx, a, &ot, span)?;
        let b = self.coerce(cx, b, &ot, span)?;
        let rt = Type::vec(result_kind, n);
        Some((cx.push(ExprKind::Binary(op, a, b), rt.clone(), span), rt))
    }
}
