//! Wave and quad intrinsics: typed from their row of the intrinsic table (`IntrinsicInfo::wave`),
//! lowered to one `Stmt::Wave` each.

use super::*;
use dxr_abi::{WaveExtra, WaveOperand};

impl Sema<'_> {
    pub(super) fn wave_intrinsic(
        &mut self,
        cx: &mut FnCx,
        intrinsic: Intrinsic,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let info = intrinsic.info();
        let Some((operand, extra)) = info.wave else {
            return Val::Poison;
        };
        let want =
            usize::from(operand != WaveOperand::None) + usize::from(extra != WaveExtra::None);
        if !self.arity(name, args, want, span) {
            return Val::Poison;
        }
        let mut ok = true;
        let value = match operand {
            WaveOperand::None => None,
            WaveOperand::Bool => {
                let v = self
                    .value(cx, &args[0])
                    .and_then(|v| self.coerce(cx, v, &Type::BOOL, args[0].span));
                ok &= v.is_some();
                v.map(|v| (v, Type::BOOL))
            }
            WaveOperand::Any | WaveOperand::Numeric | WaveOperand::Integer => {
                match self.value(cx, &args[0]) {
                    Some((v, ty)) => {
                        let fits = match (&ty, ty.scalar_kind()) {
                            (Type::Scalar(_) | Type::Vector(..), Some(k)) => match operand {
                                WaveOperand::Numeric => k != ScalarKind::Bool,
                                WaveOperand::Integer => k.is_integer(),
                                _ => true,
                            },
                            _ => false,
                        };
                        if !fits {
                            let what = match operand {
                                WaveOperand::Numeric => "a numeric scalar or vector",
                                WaveOperand::Integer => "an integer scalar or vector",
                                _ => "a scalar or vector",
                            };
                            let found = format!("found `{}`", self.type_str(&ty));
                            self.error(
                                Diagnostic::error(
                                    "E0220",
                                    args[0].span,
                                    format!("`{}` takes {what}", info.name),
                                )
                                .with_label(found),
                            );
                            ok = false;
                        }
                        Some((v, ty))
                    }
                    None => {
                        ok = false;
                        None
                    }
                }
            }
        };
        let extra = match (extra, args.last()) {
            (WaveExtra::None, _) | (_, None) => None,
            (WaveExtra::Lane, Some(extra_arg)) => {
                let v = self
                    .value(cx, extra_arg)
                    .and_then(|v| self.coerce(cx, v, &Type::UINT, extra_arg.span));
                ok &= v.is_some();
                v
            }
            (WaveExtra::Mask, Some(extra_arg)) => {
                let mask = Type::Vector(ScalarKind::Uint, 4);
                let v = self
                    .value(cx, extra_arg)
                    .and_then(|v| self.coerce(cx, v, &mask, extra_arg.span));
                ok &= v.is_some();
                v
            }
        };
        if !ok {
            return Val::Poison;
        }
        let operand_ty = value.as_ref().map(|(_, t)| t.clone());
        let ty = match info.returns {
            ValueType::Generic => operand_ty.unwrap_or(Type::UINT),
            // `WaveActiveAllEqual` of a vector compares each component.
            ValueType::Bool => match operand_ty {
                Some(Type::Vector(_, n)) if intrinsic == Intrinsic::WaveActiveAllEqual => {
                    Type::Vector(ScalarKind::Bool, n)
                }
                _ => Type::BOOL,
            },
            ValueType::Uint4 => Type::Vector(ScalarKind::Uint, 4),
            other => match value_type(other) {
                Some(t) => t,
                None => return Val::Poison,
            },
        };
        let result = cx.temp(ty.clone());
        cx.emit(
            ir::Stmt::Wave {
                op: intrinsic,
                value: value.map(|(v, _)| v),
                extra,
                result,
            },
            span,
        );
        let v = cx.push(
            ExprKind::Load(ir::Place::root(ir::PlaceRoot::Local(result))),
            ty.clone(),
            span,
        );
        Val::Value(v, ty)
    }
}
