//! Calls: DXR intrinsics (from the `dxr-abi` table), math intrinsics and user functions.

mod atomics;
mod hit_object;
mod math;
mod printf;
mod ray;
mod resource;
mod templates;
mod wave;

use crate::expr::{FnCx, Val};
use crate::types::RAY_DESC;
use crate::{Sema, TArg};
use dxr_abi::{Intrinsic, IntrinsicKind, ValueType, INTRINSICS};
use dxr_diag::{suggest, Diagnostic, Span};
use dxr_ir::{self as ir, ExprKind, MathFn, ScalarKind, Type};
use dxr_syntax::ast;
pub use math::math_intrinsics;
use math::{math_fn, unsupported_intrinsic};

/// Whether a predefined constant came with shader model 6.9 (opacity micromaps, pipeline and
/// RayQuery flags of DXR 1.2).
pub(crate) fn is_sm69_constant(name: &str) -> bool {
    name == "RAY_FLAG_FORCE_OMM_2_STATE"
        || (name.starts_with("RAYQUERY_FLAG_") && name != "RAYQUERY_FLAG_NONE")
        || name == "RAYTRACING_PIPELINE_FLAG_ALLOW_OPACITY_MICROMAPS"
}

/// How a math intrinsic is typed.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Class {
    /// Float operands and result of one shape.
    Float,
    /// Float or integer operands; the result keeps their kind.
    Numeric,
    /// `sign`: numeric in, int out.
    Sign,
    /// `dot`: vectors in, a scalar of their kind out.
    Dot,
    /// `length`, `distance`: float vectors in, float out.
    Length,
    /// `cross`: float3 × float3.
    Cross,
    /// `refract(i, n, eta)`: two float vectors and a float scalar.
    Refract,
    /// `isnan` and friends: float in, bool of the same shape out.
    Test,
    /// `any`, `all`: anything in, bool scalar out.
    Reduce,
    /// Bit counting: integers in, uint out.
    Bits,
    /// Bit reinterpretation to the given kind, same shape.
    As(ScalarKind),
    /// `f32tof16`: float in, uint out.
    ToHalf,
    /// `f16tof32`: uint in, float out.
    FromHalf,
}

fn classify(f: MathFn) -> (Class, usize) {
    use MathFn as M;
    match f {
        // Typed by `mul_transpose`, never classified.
        M::Mul | M::Transpose => (Class::Float, 2),
        M::Dot => (Class::Dot, 2),
        M::Length => (Class::Length, 1),
        M::Distance => (Class::Length, 2),
        M::Cross => (Class::Cross, 2),
        M::Refract => (Class::Refract, 3),
        M::Normalize
        | M::Sqrt
        | M::Rsqrt
        | M::Rcp
        | M::Saturate
        | M::Floor
        | M::Ceil
        | M::Trunc
        | M::Round
        | M::Frac
        | M::Degrees
        | M::Radians
        | M::Sin
        | M::Cos
        | M::Tan
        | M::Asin
        | M::Acos
        | M::Atan
        | M::Sinh
        | M::Cosh
        | M::Tanh
        | M::Exp
        | M::Exp2
        | M::Log
        | M::Log2
        | M::Log10 => (Class::Float, 1),
        M::Reflect | M::Fmod | M::Step | M::Atan2 | M::Pow => (Class::Float, 2),
        M::Lerp | M::Smoothstep | M::Faceforward => (Class::Float, 3),
        M::Ldexp => (Class::Float, 2),
        // Lowered by `out_math` and `mul_transpose`, never classified.
        M::Frexp | M::FrexpExponent | M::Determinant => (Class::Float, 1),
        M::Abs => (Class::Numeric, 1),
        M::Min | M::Max => (Class::Numeric, 2),
        M::Clamp | M::Mad => (Class::Numeric, 3),
        // Lowered by `double_math`, never classified.
        M::Fma => (Class::Numeric, 3),
        M::Sign => (Class::Sign, 1),
        M::IsNan | M::IsInf | M::IsFinite => (Class::Test, 1),
        M::Any | M::All => (Class::Reduce, 1),
        M::Countbits | M::Reversebits | M::Firstbithigh | M::Firstbitlow => (Class::Bits, 1),
        M::Asuint => (Class::As(ScalarKind::Uint), 1),
        M::Asint => (Class::As(ScalarKind::Int), 1),
        M::Asfloat => (Class::As(ScalarKind::Float), 1),
        M::F32tof16 => (Class::ToHalf, 1),
        M::F16tof32 => (Class::FromHalf, 1),
    }
}

fn value_type(v: ValueType) -> Option<Type> {
    Some(match v {
        ValueType::Void => Type::Void,
        ValueType::Bool => Type::BOOL,
        ValueType::Uint => Type::UINT,
        ValueType::Float => Type::FLOAT,
        ValueType::Uint3 => Type::Vector(ScalarKind::Uint, 3),
        ValueType::Float2 => Type::Vector(ScalarKind::Float, 2),
        ValueType::Float3 => Type::Vector(ScalarKind::Float, 3),
        ValueType::Float3x4 => Type::Matrix(ScalarKind::Float, 3, 4),
        ValueType::Float4x3 => Type::Matrix(ScalarKind::Float, 4, 3),
        ValueType::Uint4 => Type::Vector(ScalarKind::Uint, 4),
        ValueType::Generic => return None,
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
            ast::ExprKind::Ident(name) if self.is_template_name(&name.name) => {
                // A call of an unsupported template, already reported at its declaration.
                for a in args {
                    let _ = self.expr(cx, a);
                }
                return Val::Poison;
            }
            ast::ExprKind::TemplateName(name, targs)
                if self.lookup_fn_templates(&name.name).is_some() =>
            {
                return self.template_call(cx, name, targs, args, span);
            }
            ast::ExprKind::TemplateName(name, _) => {
                if !self.is_template_name(&name.name) {
                    self.error(
                        Diagnostic::error(
                            "E0211",
                            name.span,
                            format!(
                                "explicit template arguments on `{}` are not supported yet",
                                name.name
                            ),
                        )
                        .with_label("template arguments"),
                    );
                }
                for a in args {
                    let _ = self.expr(cx, a);
                }
                return Val::Poison;
            }
            ast::ExprKind::Ident(name) => name,
            ast::ExprKind::Member(base, m) => return self.method_call(cx, base, m, args, span),
            ast::ExprKind::TemplateMember(base, m, targs) => {
                return self.template_method_call(cx, base, m, targs, args, span)
            }
            _ => {
                self.error(
                    Diagnostic::error("E0230", callee.span, "this expression cannot be called")
                        .with_label("not a function"),
                );
                return Val::Poison;
            }
        };
        if let Some(ser) = self.ser_name(&name.name).filter(|n| *n != "HitObject") {
            return self.ser_call(cx, ser, name, args, span);
        }
        // A user function named like an intrinsic (`refract` with five parameters) overloads
        // it: it is called when it takes this many arguments.
        let user_fits = self.lookup_functions(&name.name).is_some_and(|ids| {
            ids.iter().any(|f| {
                let sig = &self.signatures[f.0 as usize];
                (sig.required()..=sig.params.len()).contains(&args.len())
            })
        });
        let special = Special::from_call(&name.name, args.len());
        let intrinsic_name = Intrinsic::from_name(&name.name).is_some()
            || math_fn(&name.name).is_some()
            || special.is_some();
        if user_fits && intrinsic_name && cx.this_struct.is_none() {
            if let Some(cands) = self.lookup_functions(&name.name) {
                return self.user_call(cx, &cands, name, args, span, None);
            }
        }
        if let Some(intrinsic) = Intrinsic::from_name(&name.name) {
            return self.dxr_intrinsic(cx, intrinsic, name, args, span);
        }
        match special {
            Some(w @ (Special::Sincos | Special::Modf)) => {
                return self.out_math(cx, w, name, args, span)
            }
            Some(Special::NonUniformResourceIndex) => {
                // A hint that the index differs between GPU lanes; each invocation runs alone
                // here.
                if !self.arity(name, args, 1, span) {
                    return Val::Poison;
                }
                let Some(v) = self.value(cx, &args[0]) else {
                    return Val::Poison;
                };
                return match self.coerce(cx, v, &Type::UINT, args[0].span) {
                    Some(id) => Val::Value(id, Type::UINT),
                    None => Val::Poison,
                };
            }
            Some(w @ (Special::Fma | Special::Asdouble | Special::AsuintSplit)) => {
                return self.double_math(cx, w, name, args, span)
            }
            _ => {}
        }
        if let Some(f) = math_fn(&name.name) {
            return self.math(cx, f, name, args, span);
        }
        match special {
            Some(Special::Interlocked(op)) => return self.interlocked(cx, op, name, args, span),
            Some(Special::InterlockedCompareExchange) => {
                return self.interlocked_compare(cx, true, name, args, span)
            }
            Some(Special::InterlockedCompareStore) => {
                return self.interlocked_compare(cx, false, name, args, span)
            }
            Some(w @ (Special::Select | Special::And | Special::Or)) => {
                return self.select_and_or(cx, w, name, args, span)
            }
            _ => {}
        }
        if self.lookup_functions(&name.name).is_none()
            && self.lookup_fn_templates(&name.name).is_some()
        {
            return self.template_call(cx, name, &[], args, span);
        }
        // Functions with resource parameters, alone or overloading plain ones: those are
        // tried when no plain overload takes this many arguments.
        if let Some((_, fns)) = self.lookup_resource_fns(&name.name) {
            let plain = self.lookup_functions(&name.name);
            let plain_fits = plain.as_ref().is_some_and(|ids| {
                ids.iter().any(|f| {
                    let sig = &self.signatures[f.0 as usize];
                    (sig.required()..=sig.params.len()).contains(&args.len())
                })
            });
            let resource_fits = fns.iter().any(|f| f.decl.params.len() == args.len());
            if plain.is_none() || (!plain_fits && resource_fits) {
                return self.resource_fn_call(cx, name, args, span);
            }
        }
        // Inside a method, a sibling method with resource parameters is called on `this`.
        if let Some(sid) = cx.this_struct {
            if let Some(fns) = self
                .resource_methods
                .get(&(sid, name.name.clone()))
                .cloned()
            {
                let this = ir::Place::root(ir::PlaceRoot::Param(0));
                return self.resource_method_call(cx, &fns, (this, sid), name, args, span);
            }
        }
        // Inside a method, an inherited method the struct does not define itself is called on
        // `this` viewed as the base that defines it.
        if let Some(sid) = cx.this_struct {
            let own = self
                .methods
                .get(&sid)
                .is_some_and(|ms| ms.iter().any(|(n, _)| *n == name.name));
            if !own {
                if let Some((b, inherited)) = self.base_methods(sid, &name.name) {
                    let mut this = ir::Place::root(ir::PlaceRoot::Param(0));
                    this.path.push(ir::PlaceElem::Base(b));
                    return self.user_call(
                        cx,
                        &inherited,
                        name,
                        args,
                        span,
                        Some((this, Type::Struct(b))),
                    );
                }
            }
        }
        if let Some(cands) = self.lookup_functions(&name.name) {
            // Inside a method, a sibling method is called on `this`.
            let receiver = cx.this_struct.and_then(|sid| {
                let is_method = self
                    .methods
                    .get(&sid)
                    .is_some_and(|ms| ms.iter().any(|(_, f)| cands.contains(f)));
                is_method.then(|| (ir::Place::root(ir::PlaceRoot::Param(0)), Type::Struct(sid)))
            });
            return self.user_call(cx, &cands, name, args, span, receiver);
        }
        if let Some(why) = unsupported_intrinsic(&name.name) {
            self.error(
                Diagnostic::error(
                    "E0211",
                    name.span,
                    format!("`{}` is not supported yet", name.name),
                )
                .with_label("HLSL intrinsic outside the supported subset")
                .with_note(why),
            );
            for a in args {
                let _ = self.expr(cx, a);
            }
            return Val::Poison;
        }
        if name.name == "MaybeReorderThread" || name.name.starts_with("HitObject::") {
            // SER's names live in namespace `dx` (bare `HitObject` only where it is free).
            for a in args {
                let _ = self.expr(cx, a);
            }
            self.error(
                Diagnostic::error(
                    "E0200",
                    name.span,
                    format!("cannot find `{}` in this scope", name.name),
                )
                .with_label("not declared")
                .with_suggestion(Some(format!("dx::{}", name.name)))
                .with_note("shader execution reordering is in namespace `dx`: write `dx::` before it, or `using namespace dx;`"),
            );
            return Val::Poison;
        }
        let mut visible: Vec<String> = INTRINSICS.iter().map(|i| i.name.to_string()).collect();
        visible.extend(math_intrinsics().map(str::to_string));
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
        self.error(arity_error(name, want, args.len(), span));
        false
    }

    /// A variable of a user struct type (payloads, attributes, callable parameters); the
    /// built-in triangle attributes count as one.
    fn struct_arg(
        &mut self,
        cx: &mut FnCx,
        a: &ast::Expr,
        what: &str,
    ) -> Option<(ir::Place, ir::StructId)> {
        match self.expr(cx, a) {
            Val::Place(p, Type::Struct(s)) if s != crate::types::RAY_DESC => Some((p, s)),
            Val::Poison => None,
            _ => {
                self.error(
                    Diagnostic::error(
                        "E0235",
                        a.span,
                        format!("{what} must be a variable of a user-defined struct type"),
                    )
                    .with_label("not a struct variable"),
                );
                None
            }
        }
    }

    fn method_call(
        &mut self,
        cx: &mut FnCx,
        base: &ast::Expr,
        m: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let recv = self.expr(cx, base);
        if let Val::Place(_, Type::RayQuery(_)) | Val::Value(_, Type::RayQuery(_)) = &recv {
            return self.ray_query_method(cx, recv, m, args, span);
        }
        if let Val::Place(p, Type::Struct(s)) = &recv {
            if Some(*s) == self.hit_object {
                return self.hit_object_method(cx, p.clone(), m, args, span);
            }
        }
        let (place, sid) = match recv {
            Val::Place(p, Type::Struct(sid)) => (p, sid),
            Val::Place(
                ir::Place {
                    root: ir::PlaceRoot::Global(g),
                    path,
                },
                Type::Resource(rt),
            ) if path.is_empty() => return self.resource_method(cx, g, rt, m, args, span),
            // A resource held in a struct field or local: through an alias bound to it.
            Val::Place(p, Type::Resource(rt)) => {
                let g = self.materialize_resource(cx, p, &rt, base.span);
                return self.resource_method(cx, g, rt, m, args, span);
            }
            Val::Poison => return Val::Poison,
            other => {
                let t = match other {
                    Val::Value(_, t) | Val::Place(_, t) | Val::Texel(_, _, t) => self.type_str(&t),
                    _ => "nothing".into(),
                };
                self.error(
                    Diagnostic::error(
                        "E0211",
                        m.span,
                        format!(
                            "`.{}()` on `{t}`: methods of built-in types are not supported yet",
                            m.name
                        ),
                    )
                    .with_label("method call"),
                );
                return Val::Poison;
            }
        };
        let cands: Vec<ir::FuncId> = self
            .methods
            .get(&sid)
            .map(|ms| {
                ms.iter()
                    .filter(|(n, _)| *n == m.name)
                    .map(|(_, f)| *f)
                    .collect()
            })
            .unwrap_or_default();
        // Methods with resource parameters (one instance per resource argument).
        if let Some(fns) = self.resource_methods.get(&(sid, m.name.clone())).cloned() {
            let fits = fns.iter().any(|f| {
                let required = f.decl.params.iter().filter(|p| p.default.is_none()).count();
                (required..=f.decl.params.len()).contains(&args.len())
            });
            if cands.is_empty() || fits {
                return self.resource_method_call(cx, &fns, (place, sid), m, args, span);
            }
        }
        if cands.is_empty() {
            if let Some((b, inherited)) = self.base_methods(sid, &m.name) {
                let mut place = place;
                place.path.push(ir::PlaceElem::Base(b));
                return self.user_call(
                    cx,
                    &inherited,
                    m,
                    args,
                    span,
                    Some((place, Type::Struct(b))),
                );
            }
            let def = self.module.struct_def(sid).clone();
            let names: Vec<&str> = self
                .methods
                .get(&sid)
                .map(|ms| ms.iter().map(|(n, _)| n.as_str()).collect())
                .unwrap_or_default();
            let hint = suggest(&m.name, names);
            self.error(
                Diagnostic::error(
                    "E0223",
                    m.span,
                    format!("`{}` has no method `{}`", def.name, m.name),
                )
                .with_label("unknown method")
                .with_suggestion(hint),
            );
            return Val::Poison;
        }
        self.user_call(cx, &cands, m, args, span, Some((place, Type::Struct(sid))))
    }

    fn user_call(
        &mut self,
        cx: &mut FnCx,
        cands: &[ir::FuncId],
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
        receiver: Option<(ir::Place, Type)>,
    ) -> Val {
        // The receiver of a method call is the hidden first argument.
        let (vals, spans) = match receiver {
            Some((p, t)) => (vec![Val::Place(p, t)], vec![name.span]),
            None => (Vec::new(), Vec::new()),
        };
        let Some((vals, spans)) = self.args_evaluated(cx, args, vals, spans) else {
            return Val::Poison;
        };
        self.call_with_vals(cx, cands, name, vals, spans, args.len(), span)
    }

    /// A user call whose arguments are evaluated: picks the overload and emits the call.
    #[allow(clippy::too_many_arguments)]
    fn call_with_vals(
        &mut self,
        cx: &mut FnCx,
        cands: &[ir::FuncId],
        name: &ast::Ident,
        mut vals: Vec<Val>,
        mut spans: Vec<Span>,
        nargs: usize,
        span: Span,
    ) -> Val {
        let given = vals.len();
        let arg_ty = |v: &Val| match v {
            Val::Value(_, t) | Val::Place(_, t) | Val::Texel(_, _, t) => Some(t.clone()),
            _ => None,
        };
        // Overloads: the right arity, then the most parameters whose type matches exactly.
        let best = cands
            .iter()
            .filter(|f| {
                let s = &self.signatures[f.0 as usize];
                given <= s.params.len() && given >= s.required()
            })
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
            let want = sig.params.len() - (given - nargs);
            let def = sig.span;
            self.error(arity_error(name, want, nargs, span).with_secondary(def, "defined here"));
            return Val::Poison;
        };
        let sig = self.signatures[fid.0 as usize].clone();
        // Missing trailing arguments come from the defaults, evaluated where the call is.
        for d in sig.defaults.iter().skip(given) {
            let Some(d) = d else {
                return Val::Poison;
            };
            cx.global_only += 1;
            let v = self.expr(cx, d);
            cx.global_only -= 1;
            vals.push(v);
            spans.push(d.span);
        }
        let mut out_args = Vec::new();
        for ((p, v), a_span) in sig.params.iter().zip(vals).zip(spans) {
            let a = DummySpan { span: a_span };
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
                    } else if p.name == "this" && !self.writable_quietly(&place) {
                        // A method of a read-only value (an element of a `StructuredBuffer`,
                        // a constant): it runs on a copy, as in DXC; what it writes to `this`
                        // is dropped with the copy.
                        let t = cx.temp(ty.clone());
                        let copy = ir::Place::root(ir::PlaceRoot::Local(t));
                        cx.emit(ir::Stmt::Copy(copy.clone(), place), a.span);
                        out_args.push(ir::Arg::Ref(copy));
                    } else {
                        if !self.writable(&place, a.span) {
                            return Val::Poison;
                        }
                        out_args.push(ir::Arg::Ref(place));
                    }
                }
            }
        }
        self.facts_of(cx.id).calls.push((fid, name.span));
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

/// The span of an argument (a written one, a default, or the receiver).
struct DummySpan {
    span: Span,
}

/// The value of a constant `uint`/`int` expression (literals, conversions, bit operators).
fn const_u32(cx: &FnCx, id: ir::ExprId) -> Option<u32> {
    let e = &cx.func.exprs[id.0 as usize];
    match &e.kind {
        ExprKind::Literal(ir::Literal::Uint(v)) => Some(*v),
        ExprKind::Literal(ir::Literal::Int(v)) => Some(*v as u32),
        ExprKind::Literal(ir::Literal::Bool(b)) => Some(*b as u32),
        ExprKind::Convert(a) if e.ty.scalar_kind().is_some_and(|k| k.is_integer()) => {
            let inner = &cx.func.exprs[a.0 as usize];
            if inner
                .ty
                .scalar_kind()
                .is_some_and(|k| k.is_integer() || k == ScalarKind::Bool)
            {
                const_u32(cx, *a)
            } else {
                None
            }
        }
        ExprKind::Unary(ir::UnaryOp::BitNot, a) => const_u32(cx, *a).map(|v| !v),
        ExprKind::Binary(op, a, b) => {
            let (x, y) = (const_u32(cx, *a)?, const_u32(cx, *b)?);
            Some(match op {
                ir::BinaryOp::Or => x | y,
                ir::BinaryOp::And => x & y,
                ir::BinaryOp::Xor => x ^ y,
                ir::BinaryOp::Add => x.wrapping_add(y),
                ir::BinaryOp::Shl => x.wrapping_shl(y & 31),
                _ => return None,
            })
        }
        _ => None,
    }
}

/// E0234 for a call with the wrong number of arguments.
fn arity_error(name: &ast::Ident, want: usize, found: usize, span: Span) -> Diagnostic {
    Diagnostic::error(
        "E0234",
        span,
        format!(
            "`{}` takes {want} argument{}, found {found}",
            name.name,
            if want == 1 { "" } else { "s" },
        ),
    )
    .with_label("wrong number of arguments")
}

impl Sema<'_> {
    /// A member operator of HLSL 2021 (`a + b` as `a.operator+(b)`, `-a`, `a[i]`) when `recv`
    /// is a struct; `None` leaves the built-in operator to apply.
    pub(crate) fn struct_operator(
        &mut self,
        cx: &mut FnCx,
        recv: &Val,
        op: &str,
        args: &[ast::Expr],
        span: Span,
    ) -> Option<Val> {
        let Val::Place(place, Type::Struct(sid)) = recv else {
            return None;
        };
        let name = ast::Ident {
            name: format!("operator{op}"),
            span,
        };
        let own: Vec<ir::FuncId> = self
            .methods
            .get(sid)
            .map(|ms| {
                ms.iter()
                    .filter(|(n, _)| *n == name.name)
                    .map(|(_, f)| *f)
                    .collect()
            })
            .unwrap_or_default();
        let (cands, place, ty) = if !own.is_empty() {
            (own, place.clone(), Type::Struct(*sid))
        } else if let Some((b, inherited)) = self.base_methods(*sid, &name.name) {
            let mut p = place.clone();
            p.path.push(ir::PlaceElem::Base(b));
            (inherited, p, Type::Struct(b))
        } else {
            let s = self.module.struct_def(*sid).name.clone();
            for a in args {
                let _ = self.expr(cx, a);
            }
            self.error(
                Diagnostic::error("E0221", span, format!("`{s}` defines no `operator{op}`"))
                    .with_label(format!("`{op}` on a `{s}`")),
            );
            return Some(Val::Poison);
        };
        Some(self.user_call(cx, &cands, &name, args, span, Some((place, ty))))
    }

    /// The arguments' values, in order; `None` at the first that is not a value (reported).
    fn values(&mut self, cx: &mut FnCx, args: &[ast::Expr]) -> Option<Vec<(ir::ExprId, Type)>> {
        args.iter().map(|a| self.value(cx, a)).collect()
    }

    /// Every argument evaluated after `vals` (what a call passes ahead of them, such as a
    /// method's receiver), with its span; `None` when one of them already failed.
    fn args_evaluated(
        &mut self,
        cx: &mut FnCx,
        args: &[ast::Expr],
        mut vals: Vec<Val>,
        mut spans: Vec<Span>,
    ) -> Option<(Vec<Val>, Vec<Span>)> {
        for a in args {
            let v = self.expr(cx, a);
            // `ConstantBuffer<T>` passed where a `T` is expected: a copy of its members.
            vals.push(self.view_as_struct(cx, v, a.span));
            spans.push(a.span);
        }
        (!vals.iter().any(|v| matches!(v, Val::Poison))).then_some((vals, spans))
    }
}

/// HLSL intrinsics with a lowering of their own (neither a `MathFn` nor a DXR intrinsic), each
/// name written once, in [`Special::from_call`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Special {
    /// `sincos(x, out s, out c)`
    Sincos,
    /// `modf(x, out ip)`
    Modf,
    /// `frexp(x, out e)` (a `MathFn` whose lowering is this one)
    Frexp,
    /// `NonUniformResourceIndex(i)`
    NonUniformResourceIndex,
    /// `fma(a, b, c)` (double)
    Fma,
    /// `asdouble(lo, hi)`
    Asdouble,
    /// `asuint(d, out lo, out hi)`
    AsuintSplit,
    /// `InterlockedAdd`, `…Min`, `…Max`, `…And`, `…Or`, `…Xor`, `…Exchange`
    Interlocked(ir::AtomicOp),
    /// `InterlockedCompareExchange(dest, compare, value, out original)`
    InterlockedCompareExchange,
    /// `InterlockedCompareStore(dest, compare, value)`
    InterlockedCompareStore,
    /// `select(c, a, b)`
    Select,
    /// `and(a, b)`
    And,
    /// `or(a, b)`
    Or,
}

impl Special {
    /// The special form a call of `name` with `args` arguments is.
    fn from_call(name: &str, args: usize) -> Option<Special> {
        use ir::AtomicOp as A;
        Some(match name {
            "sincos" => Special::Sincos,
            "modf" => Special::Modf,
            "NonUniformResourceIndex" => Special::NonUniformResourceIndex,
            "fma" => Special::Fma,
            "asdouble" => Special::Asdouble,
            // One argument: the bit cast, a `MathFn`.
            "asuint" if args == 3 => Special::AsuintSplit,
            "InterlockedAdd" => Special::Interlocked(A::Add),
            "InterlockedMin" => Special::Interlocked(A::Min),
            "InterlockedMax" => Special::Interlocked(A::Max),
            "InterlockedAnd" => Special::Interlocked(A::And),
            "InterlockedOr" => Special::Interlocked(A::Or),
            "InterlockedXor" => Special::Interlocked(A::Xor),
            "InterlockedExchange" => Special::Interlocked(A::Exchange),
            "InterlockedCompareExchange" => Special::InterlockedCompareExchange,
            "InterlockedCompareStore" => Special::InterlockedCompareStore,
            "select" => Special::Select,
            "and" => Special::And,
            "or" => Special::Or,
            _ => return None,
        })
    }
}
