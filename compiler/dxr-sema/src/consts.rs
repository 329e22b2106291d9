//! Constant evaluation of integer expressions (array sizes, template arguments, enumerators).

use super::*;

impl<'a> Sema<'a> {
    /// DXC's check: an integer `/` or `%` whose divisor is the constant 0 is an error (at run
    /// time D3D defines it as 0xFFFFFFFF, but a constant one is a mistake).
    pub(super) fn check_constant_divisor(&mut self, result: &ir::Type, divisor: &ast::Expr) {
        if !result.scalar_kind().is_some_and(|k| k.is_integer()) {
            return;
        }
        let before = self.diags.len();
        let v = self.const_i64(divisor);
        self.diags.truncate(before);
        if v == Some(0) {
            self.error(
                Diagnostic::error("E0254", divisor.span, "integer division by zero")
                    .with_label("this divisor is the constant 0"),
            );
        }
    }

    /// Evaluates a constant integer expression (array sizes, enum values, template arguments).
    pub(super) fn const_u32(&mut self, e: &ast::Expr) -> Option<u32> {
        let v = self.const_i64(e)?;
        if !(0..=u32::MAX as i64).contains(&v) {
            self.error(
                Diagnostic::error("E0209", e.span, format!("{v} is out of range here"))
                    .with_label("expected a non-negative 32-bit integer"),
            );
            return None;
        }
        Some(v as u32)
    }

    pub(super) fn const_i64(&mut self, e: &ast::Expr) -> Option<i64> {
        let not_const = |s: &mut Self| {
            s.error(
                Diagnostic::error("E0209", e.span, "expected a constant integer")
                    .with_label("not a constant"),
            );
            None
        };
        match &e.kind {
            ast::ExprKind::Int(i) => Some(i.value as i64),
            ast::ExprKind::Bool(b) => Some(*b as i64),
            ast::ExprKind::Ident(id) if self.local_consts.contains_key(&id.name) => {
                self.local_consts.get(&id.name).copied()
            }
            ast::ExprKind::Ident(id) => match self.lookup_global(&id.name) {
                Some(GlobalName::Builtin(i)) => Some(self.builtin_constant(i, id.span) as i64),
                Some(GlobalName::Enum(v)) => Some(v as i64),
                Some(GlobalName::Const(c)) => {
                    if self.expanding.contains(&c) {
                        return not_const(self);
                    }
                    let (init, ns) = (self.consts[c].init, self.consts[c].ns.clone());
                    self.expanding.push(c);
                    let ns = std::mem::replace(&mut self.cur_ns, ns);
                    let v = self.const_i64(init);
                    self.cur_ns = ns;
                    self.expanding.pop();
                    v
                }
                _ => not_const(self),
            },
            // `sizeof(T)` of a type (a variable's size is not a constant here).
            ast::ExprKind::SizeOf(t) => {
                let before = self.diags.len();
                match self.resolve_type(t) {
                    Some(ty) => Some(self.module.size_of(&ty) as i64),
                    None => {
                        self.diags.truncate(before);
                        not_const(self)
                    }
                }
            }
            ast::ExprKind::Unary(op, a) => {
                let v = self.const_i64(a)?;
                match op {
                    ast::UnOp::Neg => Some(v.wrapping_neg()),
                    ast::UnOp::Plus => Some(v),
                    ast::UnOp::BitNot => Some(!v),
                    ast::UnOp::Not => Some((v == 0) as i64),
                    _ => not_const(self),
                }
            }
            ast::ExprKind::Binary(op, a, b) => {
                let (x, y) = (self.const_i64(a)?, self.const_i64(b)?);
                use ast::BinOp as B;
                Some(match op {
                    B::Add => x.wrapping_add(y),
                    B::Sub => x.wrapping_sub(y),
                    B::Mul => x.wrapping_mul(y),
                    B::Div if y != 0 => x / y,
                    B::Rem if y != 0 => x % y,
                    B::Shl => x.wrapping_shl(y as u32),
                    B::Shr => x.wrapping_shr(y as u32),
                    B::BitAnd => x & y,
                    B::BitOr => x | y,
                    B::BitXor => x ^ y,
                    _ => return not_const(self),
                })
            }
            ast::ExprKind::Cast(_, a) => self.const_i64(a),
            _ => not_const(self),
        }
    }
}
