//! Matrices and 64-bit vectors (values kept as stack copies of their lanes).

use super::*;

impl Gen<'_, '_> {
    /// A fresh row-major matrix slot and its address.
    pub(super) fn mat_slot(&mut self, k: ScalarKind, r: u8, c: u8) -> Value {
        let s = self.slot(k.size() * r as u32 * c as u32);
        self.b.ins().stack_addr(PTR, s, 0)
    }

    pub(super) fn mat_row(&mut self, m: Value, k: ScalarKind, c: u8, i: u8) -> Value {
        let w = k.size() as i32;
        let lanes: Vec<Value> = (0..c)
            .map(|j| self.load_scalar(k, m, (i as i32 * c as i32 + j as i32) * w))
            .collect();
        self.build(k, &lanes)
    }

    pub(super) fn mat_store_row(&mut self, m: Value, k: ScalarKind, c: u8, i: u8, row: Value) {
        let t = Type::vec(k, c);
        let w = k.size() as i32;
        for j in 0..c {
            let l = self.lane(row, &t, j);
            self.store_scalar(k, l, m, (i as i32 * c as i32 + j as i32) * w);
        }
    }

    /// Matrix-valued expressions produce the address of a fresh row-major slot. `None` means
    /// the generic path handles it (loads, system values, calls' results).
    /// Expressions with a 64-bit vector result, lane by lane (`None`: the generic path, which
    /// goes through `lane` and `build`, handles it).
    pub(super) fn wide_expr(&mut self, kind: &ExprKind, k: ScalarKind, n: u8) -> R<Option<Value>> {
        let t = Type::Vector(k, n);
        Ok(Some(match kind {
            ExprKind::Unary(op, a) => {
                let x = self.expr(*a)?;
                let mut lanes = Vec::new();
                for i in 0..n {
                    let l = self.lane(x, &t, i);
                    lanes.push(match op {
                        ir::UnaryOp::Neg if k.is_float() => self.b.ins().fneg(l),
                        ir::UnaryOp::Neg => self.b.ins().ineg(l),
                        ir::UnaryOp::BitNot => self.b.ins().bnot(l),
                        ir::UnaryOp::Not => return invariant("`!` with a 64-bit result"),
                    });
                }
                self.build(k, &lanes)
            }
            ExprKind::Select(c, a, b) => {
                let ct = self.f.expr(*c).ty.clone();
                let cv = self.expr(*c)?;
                let x = self.expr(*a)?;
                let y = self.expr(*b)?;
                let mut lanes = Vec::new();
                for i in 0..n {
                    let ci = self.lane(cv, &ct, i.min(ct.components().unwrap_or(1) - 1));
                    let xl = self.lane(x, &t, i);
                    let yl = self.lane(y, &t, i);
                    lanes.push(self.b.ins().select(ci, xl, yl));
                }
                self.build(k, &lanes)
            }
            ExprKind::Math(ir::MathFn::Mul, args) => self.mul_vector(args, &t)?,
            ExprKind::Math(f, args) => {
                let ats: Vec<Type> = args.iter().map(|a| self.f.expr(*a).ty.clone()).collect();
                let mut vals = Vec::new();
                for a in args {
                    vals.push(self.expr(*a)?);
                }
                let mut lanes = Vec::new();
                for i in 0..n {
                    let ls: Vec<Value> = vals
                        .iter()
                        .zip(&ats)
                        .map(|(v, at)| self.lane(*v, at, i))
                        .collect();
                    lanes.push(self.scalar_math64(*f, k, &ls)?);
                }
                self.build(k, &lanes)
            }
            _ => return Ok(None),
        }))
    }

    pub(super) fn matrix_expr(
        &mut self,
        kind: &ExprKind,
        k: ScalarKind,
        r: u8,
        c: u8,
    ) -> R<Option<Value>> {
        let w = k.size() as i32;
        Ok(Some(match kind {
            ExprKind::Compose(parts) => {
                let dst = self.mat_slot(k, r, c);
                let mut idx = 0i32;
                for p in parts {
                    let pt = self.f.expr(*p).ty.clone();
                    let v = self.expr(*p)?;
                    for i in 0..pt.components().unwrap_or(1) {
                        let l = self.lane(v, &pt, i);
                        self.store_scalar(k, l, dst, idx * w);
                        idx += 1;
                    }
                }
                dst
            }
            ExprKind::Splat(s) => {
                let v = self.expr(*s)?;
                let dst = self.mat_slot(k, r, c);
                for i in 0..(r as i32 * c as i32) {
                    self.store_scalar(k, v, dst, i * w);
                }
                dst
            }
            ExprKind::Unary(_, a) => {
                let m = self.expr(*a)?;
                let dst = self.mat_slot(k, r, c);
                for i in 0..r {
                    let row = self.mat_row(m, k, c, i);
                    let neg = self.negate(row, &Type::vec(k, c));
                    self.mat_store_row(dst, k, c, i, neg);
                }
                dst
            }
            ExprKind::Binary(op, a, b) => {
                let x = self.expr(*a)?;
                let y = self.expr(*b)?;
                let dst = self.mat_slot(k, r, c);
                let rt = Type::vec(k, c);
                for i in 0..r {
                    let xr = self.mat_row(x, k, c, i);
                    let yr = self.mat_row(y, k, c, i);
                    let v = self.binary(*op, &rt, xr, yr)?;
                    self.mat_store_row(dst, k, c, i, v);
                }
                dst
            }
            ExprKind::Convert(a) => {
                let from = self
                    .f
                    .expr(*a)
                    .ty
                    .scalar_kind()
                    .unwrap_or(ScalarKind::Float);
                let m = self.expr(*a)?;
                let dst = self.mat_slot(k, r, c);
                for i in 0..(r as i32 * c as i32) {
                    let v = self.load_scalar(from, m, i * from.size() as i32);
                    let v = self.convert_scalar(v, from, k);
                    self.store_scalar(k, v, dst, i * w);
                }
                dst
            }
            ExprKind::MatrixResize(a) => {
                let Some((_, sc)) = self.f.expr(*a).ty.matrix_dims() else {
                    return invariant("resize of a non-matrix");
                };
                let m = self.expr(*a)?;
                self.rearrange(m, k, r, c, |i, j| i * sc as i32 + j)
            }
            ExprKind::Math(ir::MathFn::Transpose, args) => {
                let m = self.expr(args[0])?;
                // The source is c × r.
                self.rearrange(m, k, r, c, |i, j| j * r as i32 + i)
            }
            ExprKind::Math(ir::MathFn::Mul, args) => {
                // Matrix × matrix: row i of the result is Σ_k A[i][k] · B[k].
                let Some((_, inner)) = self.f.expr(args[0]).ty.matrix_dims() else {
                    return invariant("matrix product of a non-matrix");
                };
                let a = self.expr(args[0])?;
                let b = self.expr(args[1])?;
                let dst = self.mat_slot(k, r, c);
                for i in 0..r {
                    let mut acc: Option<Value> = None;
                    for kk in 0..inner {
                        let s = self.load_scalar(k, a, (i as i32 * inner as i32 + kk as i32) * w);
                        let row = self.mat_row(b, k, c, kk);
                        let sv = self.build(k, &vec![s; c as usize]);
                        let rt = Type::vec(k, c);
                        let p = self.binary(ir::BinaryOp::Mul, &rt, sv, row)?;
                        acc = Some(match acc {
                            None => p,
                            Some(x) => self.binary(ir::BinaryOp::Add, &rt, x, p)?,
                        });
                    }
                    let row = acc.ok_or_else(|| JitError("empty matrix product".into()))?;
                    self.mat_store_row(dst, k, c, i, row);
                }
                dst
            }
            _ => return Ok(None),
        }))
    }
}
