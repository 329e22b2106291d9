//! Calls: DXR intrinsics (from the `dxr-abi` table), math intrinsics and user functions.

use crate::expr::{FnCx, Val};
use crate::types::RAY_DESC;
use crate::Sema;
use dxr_abi::{IntrinsicKind, ValueType, INTRINSICS};
use dxr_diag::{Diagnostic, Span};
use dxr_ir::{self as ir, ExprKind, MathFn, ScalarKind, Type};
use dxr_syntax::ast;

const MATH: &[(&str, MathFn, usize)] = &[
    ("dot", MathFn::Dot, 2),
    ("normalize", MathFn::Normalize, 1),
    ("length", MathFn::Length, 1),
    ("cross", MathFn::Cross, 2),
    ("sqrt", MathFn::Sqrt, 1),
    ("abs", MathFn::Abs, 1),
    ("min", MathFn::Min, 2),
    ("max", MathFn::Max, 2),
    ("saturate", MathFn::Saturate, 1),
    ("floor", MathFn::Floor, 1),
    ("ceil", MathFn::Ceil, 1),
    ("lerp", MathFn::Lerp, 3),
];

fn value_type(v: ValueType) -> Option<Type> {
    Some(match v {
        ValueType::Void => Type::Void,
        ValueType::Bool => Type::BOOL,
        ValueType::Uint => Type::UINT,
        ValueType::Float => Type::FLOAT,
        ValueType::Uint3 => Type::Vector(ScalarKind::Uint, 3),
        ValueType::Float3 => Type::Vector(ScalarKind::Float, 3),
        ValueType::Float3x4 | ValueType::Float4x3 => return None,
    })
}

impl Sema<'_> {
    pub(crate) fn call(
        &mut self,
        cx: &mut FnCx,
        callee: &ast::Expr,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let name = match &callee.kind {
            ast::ExprKind::Ident(name) => name,
            ast::ExprKind::Member(_, m) => {
                self.error(
                    Diagnostic::error(
                        "E0211",
                        m.span,
                        format!("method calls (`.{}()`) are not supported yet", m.name),
                    )
                    .with_label("method call"),
                );
                return Val::Poison;
            }
            _ => {
                self.error(
                    Diagnostic::error("E0230", callee.span, "this expression cannot be called")
                        .with_label("not a function"),
                );
                return Val::Poison;
            }
        };
        if let Some(idx) = dxr_abi::intrinsic_index(&name.name) {
            return self.dxr_intrinsic(cx, idx, name, args, span);
        }
        if let Some((_, f, arity)) = MATH.iter().find(|(n, _, _)| *n == name.name) {
            return self.math(cx, *f, *arity, name, args, span);
        }
        if let Some(cands) = self.functions.get(&name.name).cloned() {
            return self.user_call(cx, &cands, name, args, span);
        }
        let mut visible: Vec<String> = INTRINSICS.iter().map(|i| i.name.to_string()).collect();
        visible.extend(MATH.iter().map(|(n, _, _)| n.to_string()));
        self.unknown_name(name, visible);
        for a in args {
            let _ = self.expr(cx, a);
        }
        Val::Poison
    }

    fn arity(&mut self, name: &ast::Ident, args: &[ast::Expr], want: usize, span: Span) -> bool {
        if args.len() == want {
            return true;
        }
        self.error(
            Diagnostic::error(
                "E0234",
                span,
                format!(
                    "`{}` takes {want} argument{}, found {}",
                    name.name,
                    if want == 1 { "" } else { "s" },
                    args.len()
                ),
            )
            .with_label("wrong number of arguments"),
        );
        false
    }

    fn dxr_intrinsic(
        &mut self,
        cx: &mut FnCx,
        idx: u32,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let info = &INTRINSICS[idx as usize];
        self.facts[cx.id.0 as usize]
            .intrinsics
            .push((idx, name.span));
        match info.kind {
            IntrinsicKind::SystemValue => {
                if !self.arity(name, args, 0, span) {
                    return Val::Poison;
                }
                let Some(ty) = value_type(info.returns) else {
                    self.error(
                        Diagnostic::error(
                            "E0211",
                            name.span,
                            format!(
                                "`{}` returns a matrix; matrix types are not supported yet",
                                info.name
                            ),
                        )
                        .with_label("matrix-valued system value"),
                    );
                    return Val::Poison;
                };
                Val::Value(cx.push(ExprKind::SystemValue(idx), ty.clone(), span), ty)
            }
            _ if info.name == "TraceRay" => self.trace_ray(cx, name, args, span),
            _ => {
                for a in args {
                    let _ = self.expr(cx, a);
                }
                self.error(
                    Diagnostic::error(
                        "E0212",
                        name.span,
                        format!("`{}` is not supported by the runtime yet", info.name),
                    )
                    .with_label("not implemented"),
                );
                Val::Poison
            }
        }
    }

    fn trace_ray(
        &mut self,
        cx: &mut FnCx,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        if !self.arity(name, args, 8, span) {
            for a in args {
                let _ = self.expr(cx, a);
            }
            return Val::Poison;
        }
        let accel = match self.expr(cx, &args[0]) {
            Val::Place(
                ir::Place {
                    root: ir::PlaceRoot::Global(g),
                    ..
                },
                Type::Resource(ir::ResourceType::AccelerationStructure),
            ) => Some(g),
            Val::Poison => None,
            _ => {
                self.error(
                    Diagnostic::error(
                        "E0235",
                        args[0].span,
                        "the first argument of `TraceRay` must be a `RaytracingAccelerationStructure`",
                    )
                    .with_label("not an acceleration structure"),
                );
                None
            }
        };
        let mut uints = Vec::new();
        for a in &args[1..6] {
            let v = self
                .value(cx, a)
                .and_then(|v| self.coerce(cx, v, &Type::UINT, a.span));
            uints.push(v);
        }
        let ray = match self.expr(cx, &args[6]) {
            Val::Place(p, Type::Struct(s)) if s == RAY_DESC => Some(p),
            Val::Poison => None,
            other => {
                let found = match other {
                    Val::Place(_, t) | Val::Value(_, t) => self.type_str(&t),
                    _ => "nothing".into(),
                };
                self.error(
                    Diagnostic::error(
                        "E0235",
                        args[6].span,
                        format!("the seventh argument of `TraceRay` must be a `RayDesc`, found `{found}`"),
                    )
                    .with_label("not a RayDesc variable"),
                );
                None
            }
        };
        let payload = match self.expr(cx, &args[7]) {
            Val::Place(p, Type::Struct(s)) if (s.0 as usize) >= crate::BUILTIN_STRUCTS.len() => {
                if self.writable(&p, args[7].span) {
                    Some((p, s))
                } else {
                    None
                }
            }
            Val::Poison => None,
            _ => {
                self.error(
                    Diagnostic::error(
                        "E0235",
                        args[7].span,
                        "the payload of `TraceRay` must be a variable of a user-defined struct type",
                    )
                    .with_label("not a payload struct variable"),
                );
                None
            }
        };
        let (Some(accel), Some(ray), Some((payload, payload_type))) = (accel, ray, payload) else {
            return Val::Poison;
        };
        let [Some(flags), Some(mask), Some(contribution), Some(multiplier), Some(miss)] = uints[..]
        else {
            return Val::Poison;
        };
        cx.emit(
            ir::Stmt::TraceRay(Box::new(ir::TraceRay {
                accel,
                flags,
                mask,
                contribution,
                multiplier,
                miss,
                ray,
                payload,
                payload_type,
            })),
            span,
        );
        Val::Void
    }

    fn math(
        &mut self,
        cx: &mut FnCx,
        f: MathFn,
        arity: usize,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        if !self.arity(name, args, arity, span) {
            return Val::Poison;
        }
        let mut vals = Vec::new();
        for a in args {
            match self.value(cx, a) {
                Some(v) => vals.push(v),
                None => return Val::Poison,
            }
        }
        // The common shape and kind of all operands.
        let mut ty = vals[0].1.clone();
        for v in &vals[1..] {
            let (Some(ka), Some(kb), Some(na), Some(nb)) = (
                ty.scalar_kind(),
                v.1.scalar_kind(),
                ty.components(),
                v.1.components(),
            ) else {
                return Val::Poison;
            };
            let k = if ka == ScalarKind::Float || kb == ScalarKind::Float {
                ScalarKind::Float
            } else if ka == ScalarKind::Uint || kb == ScalarKind::Uint {
                ScalarKind::Uint
            } else {
                ScalarKind::Int
            };
            let n = if na == 1 {
                nb
            } else if nb == 1 {
                na
            } else {
                na.min(nb)
            };
            ty = Type::vec(k, n);
        }
        let float_only = !matches!(f, MathFn::Abs | MathFn::Min | MathFn::Max);
        if float_only || ty.scalar_kind() == Some(ScalarKind::Bool) {
            ty = Type::vec(ScalarKind::Float, ty.components().unwrap_or(1));
        }
        let n = ty.components().unwrap_or(1);
        if f == MathFn::Cross && n != 3 {
            self.error(
                Diagnostic::error("E0236", span, "`cross` needs two `float3` operands")
                    .with_label(format!("found `{}`", self.type_str(&ty))),
            );
            return Val::Poison;
        }
        let mut ids = Vec::new();
        for (v, a) in vals.into_iter().zip(args) {
            match self.coerce(cx, v, &ty, a.span) {
                Some(id) => ids.push(id),
                None => return Val::Poison,
            }
        }
        let rt = match f {
            MathFn::Dot | MathFn::Length => Type::FLOAT,
            _ => ty,
        };
        Val::Value(cx.push(ExprKind::Math(f, ids), rt.clone(), span), rt)
    }

    fn user_call(
        &mut self,
        cx: &mut FnCx,
        cands: &[ir::FuncId],
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let mut vals = Vec::new();
        for a in args {
            vals.push(self.expr(cx, a));
        }
        if vals.iter().any(|v| matches!(v, Val::Poison)) {
            return Val::Poison;
        }
        let arg_ty = |v: &Val| match v {
            Val::Value(_, t) | Val::Place(_, t) | Val::Texel(_, _, t) => Some(t.clone()),
            _ => None,
        };
        // Overloads: the right arity, then the most parameters whose type matches exactly.
        let best = cands
            .iter()
            .filter(|f| self.signatures[f.0 as usize].params.len() == args.len())
            .max_by_key(|f| {
                self.signatures[f.0 as usize]
                    .params
                    .iter()
                    .zip(&vals)
                    .filter(|(p, v)| arg_ty(v).as_ref() == Some(&p.ty))
                    .count()
            })
            .copied();
        let Some(fid) = best else {
            let sig = &self.signatures[cands[0].0 as usize];
            let want = sig.params.len();
            let def = sig.span;
            self.error(
                Diagnostic::error(
                    "E0234",
                    span,
                    format!(
                        "`{}` takes {want} argument{}, found {}",
                        name.name,
                        if want == 1 { "" } else { "s" },
                        args.len()
                    ),
                )
                .with_label("wrong number of arguments")
                .with_secondary(def, "defined here"),
            );
            return Val::Poison;
        };
        let sig = self.signatures[fid.0 as usize].clone();
        let mut out_args = Vec::new();
        for ((p, v), a) in sig.params.iter().zip(vals).zip(args) {
            match p.kind {
                ir::ParamKind::In if p.ty.is_value() => {
                    let Some(v) = self.use_value(cx, v, a.span) else {
                        return Val::Poison;
                    };
                    let Some(v) = self.coerce(cx, v, &p.ty, a.span) else {
                        return Val::Poison;
                    };
                    out_args.push(ir::Arg::Value(v));
                }
                kind => {
                    let Val::Place(place, ty) = v else {
                        self.error(
                            Diagnostic::error(
                                "E0237",
                                a.span,
                                format!("argument for parameter `{}` must be a variable", p.name),
                            )
                            .with_label(if kind == ir::ParamKind::In {
                                "expected a struct variable"
                            } else {
                                "`out`/`inout` needs a variable"
                            }),
                        );
                        return Val::Poison;
                    };
                    if ty != p.ty {
                        self.error(
                            Diagnostic::error(
                                "E0220",
                                a.span,
                                format!(
                                    "mismatched types: parameter `{}` is `{}`, found `{}`",
                                    p.name,
                                    self.type_str(&p.ty),
                                    self.type_str(&ty)
                                ),
                            )
                            .with_label("wrong type"),
                        );
                        return Val::Poison;
                    }
                    if kind == ir::ParamKind::In {
                        out_args.push(ir::Arg::Aggregate(place));
                    } else {
                        if !self.writable(&place, a.span) {
                            return Val::Poison;
                        }
                        out_args.push(ir::Arg::Ref(place));
                    }
                }
            }
        }
        self.facts[cx.id.0 as usize].calls.push((fid, name.span));
        if sig.ret == Type::Void {
            cx.emit(ir::Stmt::Call(fid, out_args, None), span);
            Val::Void
        } else {
            let t = cx.temp(sig.ret.clone());
            cx.emit(ir::Stmt::Call(fid, out_args, Some(t)), span);
            Val::Place(ir::Place::root(ir::PlaceRoot::Local(t)), sig.ret)
        }
    }
}

/// Names of the math intrinsics sema knows (for `spec/hlsl-subset.md`).
pub fn math_intrinsics() -> impl Iterator<Item = &'static str> {
    MATH.iter().map(|(n, _, _)| *n)
}
