//! Calls: DXR intrinsics (from the `dxr-abi` table), math intrinsics and user functions.

use crate::expr::{FnCx, Val};
use crate::types::RAY_DESC;
use crate::{Sema, TArg};
use dxr_abi::{Intrinsic, IntrinsicKind, ValueType, INTRINSICS};
use dxr_diag::{suggest, Diagnostic, Span};
use dxr_ir::{self as ir, ExprKind, MathFn, ScalarKind, Type};
use dxr_syntax::ast;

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

fn math_fn(name: &str) -> Option<MathFn> {
    // Internal helpers (`$…`) cannot be named from HLSL.
    MathFn::ALL
        .iter()
        .copied()
        .find(|f| f.name() == name && !name.starts_with('$'))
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
    })
}

impl Sema<'_> {
    /// Whether `name` (as written, resolved from the current namespace) names a template.
    fn is_template_name(&self, name: &str) -> bool {
        let name = name.trim_start_matches("::");
        self.scoped_names(name)
            .iter()
            .any(|n| self.template_names.contains(n))
    }
}

/// HLSL intrinsics the project recognises but does not implement, with the reason.
fn unsupported_intrinsic(name: &str) -> Option<&'static str> {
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
        return Some("derivatives and pixel-shader intrinsics need quads of pixel-shader invocations, which ray-tracing and compute shaders do not have");
    }
    if name.starts_with("Wave") || name.starts_with("QuadRead") {
        return Some("wave intrinsics are not simulated: each invocation runs alone");
    }
    if matches!(name, "errorf" | "abort") {
        return Some("only `printf` is supported: a shader cannot stop the dispatch itself");
    }
    None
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
        if let Some(intrinsic) = Intrinsic::from_name(&name.name) {
            return self.dxr_intrinsic(cx, intrinsic, name, args, span);
        }
        if matches!(name.name.as_str(), "sincos" | "modf") {
            return self.out_math(cx, name, args, span);
        }
        if name.name == "NonUniformResourceIndex" {
            // A hint that the index differs between GPU lanes; each invocation runs alone here.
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
        if name.name == "fma"
            || name.name == "asdouble"
            || (name.name == "asuint" && args.len() == 3)
        {
            return self.double_math(cx, name, args, span);
        }
        if let Some(f) = math_fn(&name.name) {
            return self.math(cx, f, name, args, span);
        }
        if let Some(op) = name.name.strip_prefix("Interlocked").and_then(atomic_op) {
            return self.interlocked(cx, op, name, args, span);
        }
        if matches!(
            name.name.as_str(),
            "InterlockedCompareExchange" | "InterlockedCompareStore"
        ) {
            return self.interlocked_compare(cx, name, args, span);
        }
        if matches!(name.name.as_str(), "select" | "and" | "or") {
            return self.select_and_or(cx, name, args, span);
        }
        if self.lookup_functions(&name.name).is_none()
            && self.lookup_fn_templates(&name.name).is_some()
        {
            return self.template_call(cx, name, &[], args, span);
        }
        if self.lookup_functions(&name.name).is_none()
            && self.lookup_resource_fns(&name.name).is_some()
        {
            return self.resource_fn_call(cx, name, args, span);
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

    fn dxr_intrinsic(
        &mut self,
        cx: &mut FnCx,
        intrinsic: Intrinsic,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        use Intrinsic as I;
        let info = intrinsic.info();
        self.facts[cx.id.0 as usize]
            .intrinsics
            .push((intrinsic, name.span));
        match intrinsic {
            I::DispatchRaysIndex
            | I::DispatchRaysDimensions
            | I::WorldRayOrigin
            | I::WorldRayDirection
            | I::RayTMin
            | I::RayTCurrent
            | I::RayFlags
            | I::InstanceIndex
            | I::InstanceID
            | I::GeometryIndex
            | I::PrimitiveIndex
            | I::ObjectRayOrigin
            | I::ObjectRayDirection
            | I::ObjectToWorld3x4
            | I::ObjectToWorld4x3
            | I::WorldToObject3x4
            | I::WorldToObject4x3
            | I::ObjectToWorld
            | I::WorldToObject
            | I::HitKind => {
                debug_assert_eq!(info.kind, IntrinsicKind::SystemValue);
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
                Val::Value(
                    cx.push(ExprKind::SystemValue(intrinsic), ty.clone(), span),
                    ty,
                )
            }
            I::TraceRay => self.trace_ray(cx, name, args, span),
            I::Printf => self.printf(cx, name, args, span),
            I::GroupMemoryBarrier
            | I::GroupMemoryBarrierWithGroupSync
            | I::DeviceMemoryBarrier
            | I::DeviceMemoryBarrierWithGroupSync
            | I::AllMemoryBarrier
            | I::AllMemoryBarrierWithGroupSync => {
                if !self.arity(name, args, 0, span) {
                    return Val::Poison;
                }
                let (sync, device) = intrinsic.barrier_mode().unwrap_or_default();
                cx.emit(ir::Stmt::Barrier { sync, device }, span);
                Val::Void
            }
            I::IgnoreHit | I::AcceptHitAndEndSearch => {
                if !self.arity(name, args, 0, span) {
                    return Val::Poison;
                }
                let st = if intrinsic == I::IgnoreHit {
                    ir::Stmt::IgnoreHit
                } else {
                    ir::Stmt::AcceptHitAndEndSearch
                };
                cx.emit(st, span);
                Val::Void
            }
            I::ReportHit => {
                if !self.arity(name, args, 3, span) {
                    return Val::Poison;
                }
                let t = self
                    .value(cx, &args[0])
                    .and_then(|v| self.coerce(cx, v, &Type::FLOAT, args[0].span));
                let kind = self
                    .value(cx, &args[1])
                    .and_then(|v| self.coerce(cx, v, &Type::UINT, args[1].span));
                let attrs = self.struct_arg(cx, &args[2], "the attributes of `ReportHit`");
                let (Some(t), Some(kind), Some((attributes, attr_type))) = (t, kind, attrs) else {
                    return Val::Poison;
                };
                let size = self.module.size_of(&Type::Struct(attr_type));
                if size > crate::check::MAX_ATTRIBUTE_BYTES {
                    self.error(
                        Diagnostic::error(
                            "E0306",
                            args[2].span,
                            format!(
                                "attribute structs may hold at most {} bytes; this one has {size}",
                                crate::check::MAX_ATTRIBUTE_BYTES
                            ),
                        )
                        .with_label("too large"),
                    );
                    return Val::Poison;
                }
                if let Some(k) = const_u32(cx, kind) {
                    if k > 127 {
                        self.error(
                            Diagnostic::error(
                                "E0402",
                                args[1].span,
                                format!("hit kind {k} is outside 0..127"),
                            )
                            .with_label("user hit kinds are 0 to 127; 128 to 255 are reserved"),
                        );
                    }
                }
                let result = cx.temp(Type::BOOL);
                self.facts[cx.id.0 as usize]
                    .report_hits
                    .push((attr_type, args[2].span));
                cx.emit(
                    ir::Stmt::ReportHit {
                        t,
                        kind,
                        attributes,
                        attr_type,
                        result,
                    },
                    span,
                );
                Val::Place(ir::Place::root(ir::PlaceRoot::Local(result)), Type::BOOL)
            }
            I::CallShader => {
                if !self.arity(name, args, 2, span) {
                    return Val::Poison;
                }
                let index = self
                    .value(cx, &args[0])
                    .and_then(|v| self.coerce(cx, v, &Type::UINT, args[0].span));
                let param = self.struct_arg(cx, &args[1], "the parameter of `CallShader`");
                let (Some(index), Some((param, param_type))) = (index, param) else {
                    return Val::Poison;
                };
                if !self.writable(&param, args[1].span) {
                    return Val::Poison;
                }
                cx.emit(
                    ir::Stmt::CallShader {
                        index,
                        param,
                        param_type,
                    },
                    span,
                );
                Val::Void
            }
            // Not functions: a type and a storage class.
            I::RayQuery | I::Groupshared => {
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
        if let Some(v) = const_u32(cx, flags) {
            if let Some(why) = dxr_abi::ray_flags::invalid_combination(v) {
                self.error(
                    Diagnostic::error(
                        "E0401",
                        args[1].span,
                        format!("invalid ray flags 0x{v:03X}: {why}"),
                    )
                    .with_label("DXR leaves this combination undefined"),
                );
            }
        }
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
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        if matches!(f, MathFn::Mul | MathFn::Transpose | MathFn::Determinant) {
            return self.mul_transpose(cx, f, name, args, span);
        }
        if matches!(f, MathFn::Frexp | MathFn::FrexpExponent) {
            return self.out_math(cx, name, args, span);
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

    /// `buf.Load<T>(address)` and `buf.Store<T>(address, value)` on byte-address buffers
    /// (SM 6.2): T is read or written C-like (4-byte words, no padding) from that byte address.
    fn template_method_call(
        &mut self,
        cx: &mut FnCx,
        base: &ast::Expr,
        m: &ast::Ident,
        targs: &[ast::TemplateArg],
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let recv = self.expr(cx, base);
        let unsupported = |s: &mut Self, what: String| {
            s.error(
                Diagnostic::error("E0211", m.span, format!("{what} is not supported yet"))
                    .with_label("templated method"),
            );
            Val::Poison
        };
        let (g, writable) = match recv {
            Val::Place(
                ir::Place {
                    root: ir::PlaceRoot::Global(g),
                    ref path,
                },
                Type::Resource(ir::ResourceType::ByteAddress { writable }),
            ) if path.is_empty() => (g, writable),
            Val::Poison => return Val::Poison,
            _ => {
                return unsupported(
                    self,
                    format!("`.{}<…>()` outside (RW)ByteAddressBuffer", m.name),
                )
            }
        };
        let store = match m.name.as_str() {
            "Load" => false,
            "Store" => true,
            other => return unsupported(self, format!("`.{other}<…>()`")),
        };
        let [ast::TemplateArg::Type(tr)] = targs else {
            self.error(
                Diagnostic::error("E0210", m.span, format!("`{}<T>` takes one type", m.name))
                    .with_label("expected one type argument"),
            );
            return Val::Poison;
        };
        let Some(ty) = self.resolve_type(tr) else {
            return Val::Poison;
        };
        if !self.arity(m, args, if store { 2 } else { 1 }, span) {
            return Val::Poison;
        }
        let Some(addr) = self
            .value(cx, &args[0])
            .and_then(|v| self.coerce(cx, v, &Type::UINT, args[0].span))
        else {
            return Val::Poison;
        };
        if store && !writable {
            let name = self.module.global(g).name.clone();
            self.error(
                Diagnostic::error(
                    "E0206",
                    m.span,
                    format!("cannot write to `{name}`: a `ByteAddressBuffer` is read-only"),
                )
                .with_label("read-only; use RWByteAddressBuffer"),
            );
            return Val::Poison;
        }
        let raw_leaf =
            |t: &Type| matches!(t, Type::Scalar(k) | Type::Vector(k, _) if *k != ScalarKind::Bool);
        if raw_leaf(&ty) {
            if !store {
                return Val::Value(cx.push(ExprKind::RawLoad(g, addr), ty.clone(), span), ty);
            }
            let Some(v) = self
                .value(cx, &args[1])
                .and_then(|v| self.coerce(cx, v, &ty, args[1].span))
            else {
                return Val::Poison;
            };
            cx.emit(ir::Stmt::RawStore(g, addr, v), span);
            return Val::Void;
        }
        if !matches!(ty, Type::Struct(_) | Type::Array(..)) {
            let t = self.type_str(&ty);
            return unsupported(self, format!("`{}<{t}>`", m.name));
        }
        // Aggregates: one raw access per leaf, at the running C-like offset.
        let base_addr = ir::Place::root(ir::PlaceRoot::Local(cx.temp(Type::UINT)));
        cx.emit(ir::Stmt::Store(base_addr.clone(), addr), span);
        let target = if store {
            match self.expr(cx, &args[1]) {
                Val::Place(p, t) if t == ty => p,
                Val::Poison => return Val::Poison,
                _ => {
                    let t = self.type_str(&ty);
                    self.error(
                        Diagnostic::error(
                            "E0237",
                            args[1].span,
                            format!("`Store<{t}>` needs a variable of type `{t}`"),
                        )
                        .with_label("not a variable of that type"),
                    );
                    return Val::Poison;
                }
            }
        } else {
            ir::Place::root(ir::PlaceRoot::Local(cx.temp(ty.clone())))
        };
        let leaves = crate::stmt::leaves(&self.module, cx, target.clone(), &ty);
        if let Some((_, t)) = leaves.iter().find(|(_, t)| !raw_leaf(t)) {
            let t = self.type_str(t);
            return unsupported(self, format!("`{}<T>` with a `{t}` member", m.name));
        }
        let mut offset = 0;
        for (leaf, t) in leaves {
            let b = cx.push(ExprKind::Load(base_addr.clone()), Type::UINT, span);
            let o = cx.push(
                ExprKind::Literal(ir::Literal::Uint(offset)),
                Type::UINT,
                span,
            );
            let a = cx.push(ExprKind::Binary(ir::BinaryOp::Add, b, o), Type::UINT, span);
            if store {
                let v = cx.push(ExprKind::Load(leaf), t.clone(), span);
                cx.emit(ir::Stmt::RawStore(g, a, v), span);
            } else {
                let v = cx.push(ExprKind::RawLoad(g, a), t.clone(), span);
                cx.emit(ir::Stmt::Store(leaf, v), span);
            }
            offset += self.module.size_of(&t);
        }
        if store {
            Val::Void
        } else {
            Val::Place(target, ty)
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
                let q = self.materialize_resource(cx, p, &rt, base.span);
                let ir::PlaceRoot::Global(g) = q.root else {
                    return Val::Poison;
                };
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

    /// `mul` by operand shapes (fact sheet §9.5) and `transpose`.
    fn mul_transpose(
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
    fn select_and_or(
        &mut self,
        cx: &mut FnCx,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let want = if name.name == "select" { 3 } else { 2 };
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
        if name.name == "select" {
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
        let op = if name.name == "and" {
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

    /// A call of a function template: explicit arguments first, the rest deduced from the
    /// arguments passed for parameters declared as a bare template parameter; then the
    /// instance for those types is called like any function.
    fn template_call(
        &mut self,
        cx: &mut FnCx,
        name: &ast::Ident,
        targs: &[ast::TemplateArg],
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let Some((qname, templates)) = self.lookup_fn_templates(&name.name) else {
            return Val::Poison;
        };
        let Some((vals, spans)) = self.args_evaluated(cx, args, Vec::new(), Vec::new()) else {
            return Val::Poison;
        };
        let arg_ty = |v: &Val| match v {
            Val::Value(_, t) | Val::Place(_, t) | Val::Texel(_, _, t) => Some(t.clone()),
            _ => None,
        };
        let mut last_error = None;
        for t in &templates {
            if targs.len() > t.params.len() {
                last_error = Some((
                    name.span,
                    format!(
                        "`{}` takes {} template argument{}, found {}",
                        name.name,
                        t.params.len(),
                        if t.params.len() == 1 { "" } else { "s" },
                        targs.len()
                    ),
                ));
                continue;
            }
            let mut bound: Vec<Option<TArg>> = t.params.iter().map(|_| None).collect();
            let before = self.diags.len();
            let mut bad_explicit = false;
            for (i, a) in targs.iter().enumerate() {
                match self.template_arg(a, t.consts[i]) {
                    Some(v) => bound[i] = Some(v),
                    None => bad_explicit = true,
                }
            }
            if bad_explicit {
                // Another overload may take these arguments; report this one's reason only if
                // none does.
                let first = self.diags.drain(before..).next();
                last_error = first.map(|d| (d.span, d.message));
                continue;
            }
            let mut conflict = None;
            let mut bind =
                |bound: &mut Vec<Option<TArg>>, i: usize, at: TArg, s: &Self| match &bound[i] {
                    None => bound[i] = Some(at),
                    Some(b) if *b != at && i >= targs.len() => {
                        conflict = Some(format!(
                            "template parameter `{}` of `{}` is deduced as both `{}` and `{}`",
                            t.params[i],
                            name.name,
                            s.show_targs(std::slice::from_ref(b)),
                            s.show_targs(std::slice::from_ref(&at))
                        ));
                    }
                    Some(_) => {}
                };
            for (p, v) in t.decl.params.iter().zip(&vals) {
                let Some(at) = arg_ty(v) else { continue };
                let param_index = |n: &str, is_const: bool| {
                    t.params
                        .iter()
                        .zip(&t.consts)
                        .position(|(p, c)| p == n && *c == is_const)
                };
                if p.ty.args.is_empty() {
                    if let Some(i) = param_index(&p.ty.name.name, false) {
                        bind(&mut bound, i, TArg::Type(at), self);
                    }
                    continue;
                }
                // `Pair<T>` given a `Pair<float>`: T is what that instance was made with.
                let Type::Struct(sid) = at else { continue };
                let Some((sq, _)) = self.lookup_struct_template(&p.ty.name.name) else {
                    continue;
                };
                let Some(made_with) = self
                    .struct_instances
                    .iter()
                    .find(|((n, _), ty)| *n == sq && **ty == Type::Struct(sid))
                    .map(|((_, a), _)| a.clone())
                else {
                    continue;
                };
                for (written, value) in p.ty.args.iter().zip(made_with) {
                    let n = match written {
                        ast::TemplateArg::Type(tr) if tr.args.is_empty() => &tr.name.name,
                        ast::TemplateArg::Expr(ast::Expr {
                            kind: ast::ExprKind::Ident(id),
                            ..
                        }) => &id.name,
                        _ => continue,
                    };
                    if let Some(i) = param_index(n, matches!(value, TArg::Const(_))) {
                        bind(&mut bound, i, value, self);
                    }
                }
            }
            if let Some(c) = conflict {
                last_error = Some((name.span, c));
                continue;
            }
            if let Some(i) = bound.iter().position(|b| b.is_none()) {
                last_error = Some((
                    name.span,
                    format!(
                        "cannot deduce template parameter `{}` of `{}`: give it as `{}<…>(…)`",
                        t.params[i], name.name, name.name
                    ),
                ));
                continue;
            }
            let targs: Vec<TArg> = bound.into_iter().flatten().collect();
            let Some(fid) = self.instantiate(&qname, t, targs) else {
                return Val::Poison;
            };
            return self.call_with_vals(cx, &[fid], name, vals, spans, args.len(), span);
        }
        let (at, msg) = last_error
            .unwrap_or_else(|| (name.span, format!("no instance of `{}` fits", name.name)));
        let label = if at == name.span {
            "template call"
        } else {
            "template argument"
        };
        self.error(Diagnostic::error("E0246", at, msg).with_label(label));
        Val::Poison
    }

    /// A call of a function with resource parameters: the instance for the resources passed
    /// (each a binding, so the callee reads it directly); the other arguments go as usual.
    fn resource_fn_call(
        &mut self,
        cx: &mut FnCx,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let Some((qname, fns)) = self.lookup_resource_fns(&name.name) else {
            return Val::Poison;
        };
        let Some((vals, spans)) = self.args_evaluated(cx, args, Vec::new(), Vec::new()) else {
            return Val::Poison;
        };
        // The overload whose parameter count fits and whose resource parameters get resources.
        for f in &fns {
            if f.decl.params.len() != vals.len() {
                continue;
            }
            let mut bound = Vec::new();
            let mut rest = Vec::new();
            let mut rest_spans = Vec::new();
            let mut fits = true;
            for ((p, v), s) in f.decl.params.iter().zip(&vals).zip(&spans) {
                match (crate::is_resource_type_name(&p.ty.name.name), v) {
                    (
                        true,
                        Val::Place(
                            ir::Place {
                                root: ir::PlaceRoot::Global(g),
                                path,
                            },
                            Type::Resource(_),
                        ),
                    ) if path.is_empty()
                        && !matches!(
                            self.module.global(*g).kind,
                            ir::GlobalKind::Resource { slot, .. }
                                if slot & dxr_abi::RESOURCE_ALIAS_BIT != 0
                        ) =>
                    {
                        bound.push((p.name.name.clone(), *g))
                    }
                    (true, _) => fits = false,
                    (false, v) => {
                        rest.push(v.clone());
                        rest_spans.push(*s);
                    }
                }
            }
            if !fits {
                continue;
            }
            let Some(fid) = self.instantiate_with_resources(&qname, f, bound) else {
                return Val::Poison;
            };
            let n = rest.len();
            return self.call_with_vals(cx, &[fid], name, rest, rest_spans, n, span);
        }
        self.error(
            Diagnostic::error(
                "E0235",
                name.span,
                format!(
                    "no `{}` takes these arguments: resource parameters need a resource (a global binding) of the declared kind",
                    name.name
                ),
            )
            .with_label("resource argument expected"),
        );
        Val::Poison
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
        let required = |s: &crate::Signature| {
            s.defaults
                .iter()
                .rposition(|d| d.is_none())
                .map_or(0, |i| i + 1)
        };
        let arg_ty = |v: &Val| match v {
            Val::Value(_, t) | Val::Place(_, t) | Val::Texel(_, _, t) => Some(t.clone()),
            _ => None,
        };
        // Overloads: the right arity, then the most parameters whose type matches exactly.
        let best = cands
            .iter()
            .filter(|f| {
                let s = &self.signatures[f.0 as usize];
                given <= s.params.len() && given >= required(s)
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
    MathFn::ALL
        .iter()
        .map(|f| f.name())
        .filter(|n| !n.starts_with('$'))
        .chain(["sincos", "modf"])
}

/// The span of an argument (a written one, a default, or the receiver).
struct DummySpan {
    span: Span,
}

/// Resource methods of HLSL outside the subset: named in an E0211 error, not "unknown".
/// The method-table class of a resource type.
fn resource_class(rt: &ir::ResourceType) -> dxr_abi::ResourceClasses {
    use dxr_abi::ResourceClasses as C;
    use ir::ResourceType as R;
    match rt {
        R::Buffer {
            stream: ir::Stream::Append,
            ..
        } => C::APPEND,
        R::Buffer {
            stream: ir::Stream::Consume,
            ..
        } => C::CONSUME,
        R::Buffer {
            writable: true,
            structured: true,
            ..
        } => C(C::BUFFER.0 | C::RW_STRUCTURED.0),
        R::Buffer { .. } => C::BUFFER,
        R::ByteAddress { writable: false } => C::BYTE_ADDRESS,
        R::ByteAddress { writable: true } => C::RW_BYTE_ADDRESS,
        R::Texture2D(..) => C::TEXTURE_2D,
        R::RwTexture2D(..) | R::Texture(_, _, _, true) => C::RW_TEXTURE,
        R::Texture(shape, _, _, false) if shape.cube() => C::TEXTURE_CUBE,
        R::Texture(..) => C::TEXTURE_LAYERED,
        R::Sampler | R::AccelerationStructure => C::NONE,
    }
}

/// The atomic operation of an `Interlocked*` byte-address method.
fn atomic_method(m: dxr_abi::ResourceMethod) -> Option<ir::AtomicOp> {
    use dxr_abi::ResourceMethod as M;
    use ir::AtomicOp as A;
    Some(match m {
        M::InterlockedAdd => A::Add,
        M::InterlockedMin => A::Min,
        M::InterlockedMax => A::Max,
        M::InterlockedAnd => A::And,
        M::InterlockedOr => A::Or,
        M::InterlockedXor => A::Xor,
        M::InterlockedExchange => A::Exchange,
        _ => return None,
    })
}

impl Sema<'_> {
    /// Whether a method of the table can be lowered on a resource of class `class`; if not,
    /// reports why: a method outside the subset (E0211) or one that needs derivatives (E0243).
    fn method_usable(
        &mut self,
        m: &ast::Ident,
        meth: dxr_abi::ResourceMethod,
        class: dxr_abi::ResourceClasses,
    ) -> bool {
        use dxr_abi::MethodSupport as S;
        match meth.support() {
            S::Unsupported => {
                self.unsupported_method(m);
                false
            }
            S::NeedsDerivatives if meth.on(class) => {
                self.error(
                    Diagnostic::error(
                        "E0243",
                        m.span,
                        format!("`{}` needs screen-space derivatives, which ray-tracing stages do not have", m.name),
                    )
                    .with_label("not available in ray-tracing shaders")
                    .with_note("use SampleLevel (or SampleGrad) with an explicit level"),
                );
                false
            }
            _ => true,
        }
    }

    /// E0223 for a method the resource does not have, with the nearest of its methods.
    fn unknown_method(
        &mut self,
        rt: &ir::ResourceType,
        m: &ast::Ident,
        class: dxr_abi::ResourceClasses,
    ) -> Val {
        let names = dxr_abi::ResourceMethod::supported_on(class).map(|m| m.name());
        let hint = suggest(&m.name, names);
        let t = self.type_str(&Type::Resource(rt.clone()));
        self.error(
            Diagnostic::error("E0223", m.span, format!("`{t}` has no method `{}`", m.name))
                .with_label("unknown method")
                .with_suggestion(hint),
        );
        Val::Poison
    }
}

impl Sema<'_> {
    fn unsupported_method(&mut self, m: &ast::Ident) -> Val {
        self.error(
            Diagnostic::error(
                "E0211",
                m.span,
                format!("`{}` is not supported yet", m.name),
            )
            .with_label("resource method outside the supported subset")
            .with_note("spec/hlsl-subset.md lists the resource methods that are supported"),
        );
        Val::Poison
    }
}

fn atomic_op(name: &str) -> Option<ir::AtomicOp> {
    use ir::AtomicOp as A;
    Some(match name {
        "Add" => A::Add,
        "Min" => A::Min,
        "Max" => A::Max,
        "And" => A::And,
        "Or" => A::Or,
        "Xor" => A::Xor,
        "Exchange" => A::Exchange,
        _ => return None,
    })
}

impl Sema<'_> {
    /// Stores `value` (a uint) into the `out` argument `arg`.
    /// `sincos(x, out s, out c)`, `modf(x, out ip)` and `frexp(x, out e)`: `x` is evaluated
    /// once; the out arguments are written in order.
    fn out_math(
        &mut self,
        cx: &mut FnCx,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let which = name.name.as_str();
        let want = if which == "sincos" { 3 } else { 2 };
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
                    format!("`{which}` takes a float scalar or vector"),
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
            "sincos" => {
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
            "modf" => {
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

    fn store_out(&mut self, cx: &mut FnCx, arg: &ast::Expr, value: ir::ExprId, span: Span) -> bool {
        self.store_out_value(cx, arg, (value, Type::UINT), span)
    }

    /// `fma(a, b, c)` (double only), `asdouble(lo, hi)` and `asuint(d, out lo, out hi)`.
    fn double_math(
        &mut self,
        cx: &mut FnCx,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let which = name.name.as_str();
        let want = if which == "asdouble" { 2 } else { 3 };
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
                        format!("`{which}` on vectors is not supported yet"),
                    )
                    .with_label(format!("found `{}`", s.type_str(&v.1)))
                    .with_note("vectors of 64-bit types are not supported; call it per component"),
                );
                return None;
            }
            s.coerce(cx, v, to, a.span)
        };
        match which {
            "fma" => {
                let mut ids = Vec::new();
                for a in args {
                    match scalar(self, cx, a, &double) {
                        Some(id) => ids.push(id),
                        None => return Val::Poison,
                    }
                }
                Val::Value(
                    cx.push(ExprKind::Math(MathFn::Fma, ids), double.clone(), span),
                    double,
                )
            }
            "asdouble" => {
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

    fn store_out_value(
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

    fn get_dimensions(
        &mut self,
        cx: &mut FnCx,
        g: ir::GlobalId,
        what: &[ir::ResourceInfo],
        m: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        // `Texture2D.GetDimensions(mip, out w, out h, out levels)` has a leading mip level.
        let (skip, what): (usize, Vec<Option<ir::ResourceInfo>>) = if args.len() == what.len() + 2 {
            let mut w: Vec<Option<ir::ResourceInfo>> = what.iter().map(|x| Some(*x)).collect();
            w.push(None);
            (1, w)
        } else {
            (0, what.iter().map(|x| Some(*x)).collect())
        };
        if !self.arity(m, args, skip + what.len(), span) {
            return Val::Poison;
        }
        for (a, w) in args[skip..].iter().zip(what) {
            // Only mip level 0 exists, so the level count is 1.
            let v = match w {
                Some(w) => cx.push(ExprKind::ResourceInfo(g, w), Type::UINT, span),
                None => cx.push(ExprKind::Literal(ir::Literal::Uint(1)), Type::UINT, span),
            };
            if !self.store_out(cx, a, v, span) {
                return Val::Poison;
            }
        }
        Val::Void
    }

    /// Methods of `Texture1D`, `Texture2DArray`, `Texture3D` and `TextureCube`: texels are
    /// addressed as (x, y, layer).
    #[allow(clippy::too_many_arguments)]
    fn layered_texture_method(
        &mut self,
        cx: &mut FnCx,
        g: ir::GlobalId,
        (shape, rw): (dxr_abi::TextureShape, bool),
        k: ScalarKind,
        n: u8,
        (m, meth): (&ast::Ident, dxr_abi::ResourceMethod),
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        use dxr_abi::ResourceMethod as M;
        use dxr_abi::TextureShape as S;
        use ir::ResourceInfo as I;
        let lit = |cx: &mut FnCx, v: u32| {
            cx.push(ExprKind::Literal(ir::Literal::Uint(v)), Type::UINT, span)
        };
        let u3 = Type::vec(ScalarKind::Uint, 3);
        match meth {
            M::Load => {
                if !self.arity(m, args, 1, span) {
                    return Val::Poison;
                }
                // 1D: int2 (x, mip); arrays and 3D: int4 (x, y, layer, mip); only mip 0 exists.
                // RW textures have no mip: int and int3.
                let want = match (shape, rw) {
                    (S::Tex1D, false) => 2,
                    (S::Tex1D, true) => 1,
                    // (x, slice[, mip])
                    (S::Tex1DArray, false) => 3,
                    (S::Tex1DArray, true) => 2,
                    (_, false) => 4,
                    (_, true) => 3,
                };
                let Some(c) = self.value(cx, &args[0]).and_then(|v| {
                    self.coerce(cx, v, &Type::vec(ScalarKind::Int, want), args[0].span)
                }) else {
                    return Val::Poison;
                };
                let c = cx.push(
                    ExprKind::Convert(c),
                    Type::vec(ScalarKind::Uint, want),
                    span,
                );
                let xyz = if shape == S::Tex1D {
                    let x = if want == 1 {
                        c
                    } else {
                        cx.push(ExprKind::Swizzle(c, vec![0]), Type::UINT, span)
                    };
                    let (y, z) = (lit(cx, 0), lit(cx, 0));
                    cx.push(ExprKind::Compose(vec![x, y, z]), u3.clone(), span)
                } else if shape == S::Tex1DArray {
                    let c2 = cx.clone_expr(c);
                    let x = cx.push(ExprKind::Swizzle(c, vec![0]), Type::UINT, span);
                    let sl = cx.push(ExprKind::Swizzle(c2, vec![1]), Type::UINT, span);
                    let y = lit(cx, 0);
                    cx.push(ExprKind::Compose(vec![x, y, sl]), u3.clone(), span)
                } else {
                    cx.push(ExprKind::Swizzle(c, vec![0, 1, 2]), u3.clone(), span)
                };
                let t = Type::vec(k, n);
                Val::Value(cx.push(ExprKind::TextureLoad(g, xyz), t.clone(), span), t)
            }
            M::GetDimensions => {
                let what: &[ir::ResourceInfo] = match shape {
                    S::Tex1D => &[I::Width],
                    S::Tex1DArray => &[I::Width, I::Depth],
                    S::Cube => &[I::Width, I::Height],
                    S::Tex2DArray | S::Tex3D => &[I::Width, I::Height, I::Depth],
                    S::CubeArray => &[I::Width, I::Height, I::Cubes],
                };
                self.get_dimensions(cx, g, what, m, args, span)
            }
            M::SampleLevel | M::SampleGrad => {
                let want = if meth == M::SampleLevel { 3 } else { 4 };
                if args.len() != want {
                    if args.len() == want + 1 {
                        self.error(
                            Diagnostic::error(
                                "E0211",
                                args[want].span,
                                format!(
                                    "texel offsets on `{}` are not supported yet",
                                    shape.hlsl()
                                ),
                            )
                            .with_label("offset argument"),
                        );
                    } else {
                        self.arity(m, args, want, span);
                    }
                    return Val::Poison;
                }
                let Some(sampler) = self.sampler_arg(cx, &args[0]) else {
                    return Val::Poison;
                };
                // Coordinates as float4 lanes: 1D takes u, 1D arrays (u, slice), the others
                // (u, v, layer) or a direction, cube arrays (direction, cube).
                let f4 = Type::vec(ScalarKind::Float, 4);
                let width = match shape {
                    S::Tex1D => 1,
                    S::Tex1DArray => 2,
                    S::CubeArray => 4,
                    _ => 3,
                };
                let Some(c) = self.value(cx, &args[1]).and_then(|v| {
                    let t = if width == 1 {
                        Type::FLOAT
                    } else {
                        Type::vec(ScalarKind::Float, width)
                    };
                    self.coerce(cx, v, &t, args[1].span)
                }) else {
                    return Val::Poison;
                };
                let mut parts = vec![c];
                for _ in width..4 {
                    parts.push(cx.push(
                        ExprKind::Literal(ir::Literal::Float(0.0)),
                        Type::FLOAT,
                        span,
                    ));
                }
                let uv = cx.push(ExprKind::Compose(parts), f4, span);
                let lod = if meth == M::SampleLevel {
                    let Some(l) = self
                        .value(cx, &args[2])
                        .and_then(|v| self.coerce(cx, v, &Type::FLOAT, args[2].span))
                    else {
                        return Val::Poison;
                    };
                    l
                } else {
                    for a in &args[2..] {
                        let _ = self.value(cx, a);
                    }
                    cx.push(
                        ExprKind::Literal(ir::Literal::Float(0.0)),
                        Type::FLOAT,
                        span,
                    )
                };
                let f4 = Type::vec(ScalarKind::Float, 4);
                let s = cx.push(
                    ExprKind::Sample {
                        texture: g,
                        sampler,
                        uv,
                        lod,
                    },
                    f4,
                    span,
                );
                let t = Type::vec(ScalarKind::Float, n);
                let s = if n < 4 {
                    cx.push(ExprKind::Swizzle(s, (0..n).collect()), t.clone(), span)
                } else {
                    s
                };
                let rt = Type::vec(k, n);
                let s = if k != ScalarKind::Float {
                    cx.push(ExprKind::Convert(s), rt.clone(), span)
                } else {
                    s
                };
                Val::Value(s, rt)
            }
            // [policy] Gather reads one 2D level; arrays and cubes are outside the subset.
            M::Gather | M::GatherRed | M::GatherGreen | M::GatherBlue | M::GatherAlpha => {
                self.unsupported_method(m)
            }
            _ => {
                let rt = ir::ResourceType::Texture(shape, k, n, rw);
                let class = resource_class(&rt);
                self.unknown_method(&rt, m, class)
            }
        }
    }

    fn resource_method(
        &mut self,
        cx: &mut FnCx,
        g: ir::GlobalId,
        rt: ir::ResourceType,
        m: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        use ir::ResourceInfo as I;
        use ir::ResourceType as R;
        let method = m.name.as_str();
        let place = || ir::Place::root(ir::PlaceRoot::Global(g));
        let class = resource_class(&rt);
        let unknown = |s: &mut Self| s.unknown_method(&rt, m, class);
        let Some(meth) = dxr_abi::ResourceMethod::from_name(method) else {
            return unknown(self);
        };
        if !self.method_usable(m, meth, class) {
            return Val::Poison;
        }
        use dxr_abi::ResourceMethod as M;
        match &rt {
            R::Buffer { elem, .. } => match meth {
                M::IncrementCounter | M::DecrementCounter | M::Append | M::Consume => {
                    if !meth.on(class) {
                        let t = self.type_str(&Type::Resource(rt.clone()));
                        self.error(
                            Diagnostic::error(
                                "E0223",
                                m.span,
                                format!("`{t}` has no method `{method}`"),
                            )
                            .with_label("wrong buffer kind")
                            .with_note("`IncrementCounter`/`DecrementCounter` are RWStructuredBuffer's, `Append` AppendStructuredBuffer's, `Consume` ConsumeStructuredBuffer's"),
                        );
                        return Val::Poison;
                    }
                    let want = usize::from(meth == M::Append);
                    if !self.arity(m, args, want, span) {
                        return Val::Poison;
                    }
                    let delta = if matches!(meth, M::Append | M::IncrementCounter) {
                        1
                    } else {
                        -1
                    };
                    let old = cx.temp(Type::UINT);
                    cx.emit(
                        ir::Stmt::CounterAdd {
                            buffer: g,
                            delta,
                            old,
                        },
                        span,
                    );
                    let old = cx.push(
                        ExprKind::Load(ir::Place::root(ir::PlaceRoot::Local(old))),
                        Type::UINT,
                        span,
                    );
                    // DecrementCounter and Consume see the counter after the decrement.
                    let index = if delta < 0 {
                        let one =
                            cx.push(ExprKind::Literal(ir::Literal::Uint(1)), Type::UINT, span);
                        cx.push(
                            ExprKind::Binary(ir::BinaryOp::Sub, old, one),
                            Type::UINT,
                            span,
                        )
                    } else {
                        old
                    };
                    let mut p = place();
                    p.path.push(ir::PlaceElem::Index(index));
                    match meth {
                        M::Append => {
                            // Past the buffer's end the element is dropped, as any such write.
                            self.initialize(cx, p, elem, &args[0]);
                            Val::Void
                        }
                        M::Consume => Val::Place(p, (**elem).clone()),
                        _ => Val::Value(index, Type::UINT),
                    }
                }
                _ if !meth.on(class) => unknown(self),
                M::Load => {
                    if !self.arity(m, args, 1, span) {
                        return Val::Poison;
                    }
                    let Some(i) = self
                        .value(cx, &args[0])
                        .and_then(|v| self.coerce(cx, v, &Type::UINT, args[0].span))
                    else {
                        return Val::Poison;
                    };
                    let mut p = place();
                    p.path.push(ir::PlaceElem::Index(i));
                    Val::Place(p, (**elem).clone())
                }
                M::GetDimensions => self.get_dimensions(
                    cx,
                    g,
                    &[I::Width, I::Stride][..if args.len() == 1 { 1 } else { 2 }],
                    m,
                    args,
                    span,
                ),
                _ => unknown(self),
            },
            _ if !meth.on(class) => unknown(self),
            R::ByteAddress { writable }
                if atomic_method(meth).is_some()
                    || matches!(
                        meth,
                        M::InterlockedCompareExchange | M::InterlockedCompareStore
                    ) =>
            {
                // `buf.InterlockedAdd(offset, value[, out original])` and the compare forms:
                // on the 32-bit word at a byte offset.
                if !*writable {
                    let t = self.type_str(&Type::Resource(rt.clone()));
                    self.error(
                        Diagnostic::error(
                            "E0206",
                            m.span,
                            format!("`{method}` needs a writable buffer; `{t}` is read-only"),
                        )
                        .with_label("read-only buffer"),
                    );
                    return Val::Poison;
                }
                let op = atomic_method(meth);
                let compare = matches!(
                    meth,
                    M::InterlockedCompareExchange | M::InterlockedCompareStore
                );
                if op.is_none() && !compare {
                    return unknown(self);
                }
                let want = match (op, meth) {
                    (Some(_), _) => 3,
                    (None, M::InterlockedCompareExchange) => 4,
                    _ => 3,
                };
                if args.len() != want && !(op.is_some() && args.len() == 2) {
                    self.arity(m, args, want, span);
                    return Val::Poison;
                }
                let Some(off) = self
                    .value(cx, &args[0])
                    .and_then(|v| self.coerce(cx, v, &Type::UINT, args[0].span))
                else {
                    return Val::Poison;
                };
                let mut p = place();
                p.path.push(ir::PlaceElem::Byte(off));
                if compare {
                    return self.compare_exchange(
                        cx,
                        p,
                        Type::UINT,
                        &args[1..],
                        meth == M::InterlockedCompareExchange,
                        span,
                    );
                }
                let Some(v) = self
                    .value(cx, &args[1])
                    .and_then(|v| self.coerce(cx, v, &Type::UINT, args[1].span))
                else {
                    return Val::Poison;
                };
                let Some(old) = self.atomic_original(cx, args.get(2), &Type::UINT) else {
                    return Val::Poison;
                };
                cx.emit(
                    ir::Stmt::Atomic(op.unwrap_or(ir::AtomicOp::Add), p, v, old),
                    span,
                );
                Val::Void
            }
            R::ByteAddress { writable } => {
                let (store, n) = match meth {
                    M::Load => (false, 1),
                    M::Load2 => (false, 2),
                    M::Load3 => (false, 3),
                    M::Load4 => (false, 4),
                    M::Store => (true, 1),
                    M::Store2 => (true, 2),
                    M::Store3 => (true, 3),
                    M::Store4 => (true, 4),
                    M::GetDimensions => {
                        return self.get_dimensions(cx, g, &[I::Bytes], m, args, span)
                    }
                    _ => return unknown(self),
                };
                let ty = Type::vec(ScalarKind::Uint, n);
                if !self.arity(m, args, if store { 2 } else { 1 }, span) {
                    return Val::Poison;
                }
                let Some(addr) = self
                    .value(cx, &args[0])
                    .and_then(|v| self.coerce(cx, v, &Type::UINT, args[0].span))
                else {
                    return Val::Poison;
                };
                if !store {
                    return Val::Value(cx.push(ExprKind::RawLoad(g, addr), ty.clone(), span), ty);
                }
                if !writable {
                    let name = self.module.global(g).name.clone();
                    self.error(
                        Diagnostic::error(
                            "E0206",
                            m.span,
                            format!("cannot write to `{name}`: a `ByteAddressBuffer` is read-only"),
                        )
                        .with_label("read-only; use RWByteAddressBuffer"),
                    );
                    return Val::Poison;
                }
                let Some(v) = self
                    .value(cx, &args[1])
                    .and_then(|v| self.coerce(cx, v, &ty, args[1].span))
                else {
                    return Val::Poison;
                };
                cx.emit(ir::Stmt::RawStore(g, addr, v), span);
                Val::Void
            }
            R::Texture(shape, k, n, rw) => {
                self.layered_texture_method(cx, g, (*shape, *rw), *k, *n, (m, meth), args, span)
            }
            R::Texture2D(k, n) | R::RwTexture2D(k, n) => {
                let sampled = matches!(rt, R::Texture2D(..));
                match meth {
                    M::Load => {
                        // Texture2D.Load(int3 location, int2 offset) takes a texel offset.
                        let with_offset = sampled && args.len() == 2;
                        if !with_offset && !self.arity(m, args, 1, span) {
                            return Val::Poison;
                        }
                        let Some(c) = self.value(cx, &args[0]) else {
                            return Val::Poison;
                        };
                        // Texture2D.Load takes int3(x, y, mip); only mip 0 exists.
                        let want = if sampled { 3 } else { 2 };
                        let Some(c) =
                            self.coerce(cx, c, &Type::vec(ScalarKind::Int, want), args[0].span)
                        else {
                            return Val::Poison;
                        };
                        let i2 = Type::vec(ScalarKind::Int, 2);
                        let mut xy = cx.push(ExprKind::Swizzle(c, vec![0, 1]), i2.clone(), span);
                        if let Some(off) = args.get(1) {
                            let Some(o) = self
                                .value(cx, off)
                                .and_then(|v| self.coerce(cx, v, &i2, off.span))
                            else {
                                return Val::Poison;
                            };
                            xy = cx.push(ExprKind::Binary(ir::BinaryOp::Add, xy, o), i2, span);
                        }
                        let xy =
                            cx.push(ExprKind::Convert(xy), Type::vec(ScalarKind::Uint, 2), span);
                        let t = Type::vec(*k, *n);
                        Val::Value(cx.push(ExprKind::TextureLoad(g, xy), t.clone(), span), t)
                    }
                    M::GetDimensions => {
                        self.get_dimensions(cx, g, &[I::Width, I::Height], m, args, span)
                    }
                    M::Gather | M::GatherRed | M::GatherGreen | M::GatherBlue | M::GatherAlpha => {
                        if args.len() != 2 && args.len() != 3 {
                            self.arity(m, args, 2, span);
                            return Val::Poison;
                        }
                        let Some((sampler, uv)) =
                            self.sampler_and_uv(cx, g, &args[0], &args[1], args.get(2), span)
                        else {
                            return Val::Poison;
                        };
                        let channel = match meth {
                            M::GatherGreen => 1,
                            M::GatherBlue => 2,
                            M::GatherAlpha => 3,
                            _ => 0,
                        };
                        let t = Type::vec(*k, 4);
                        let e = ExprKind::Gather {
                            texture: g,
                            sampler,
                            uv,
                            channel,
                        };
                        Val::Value(cx.push(e, t.clone(), span), t)
                    }
                    M::SampleLevel | M::SampleGrad => {
                        let want = if meth == M::SampleLevel { 3 } else { 4 };
                        if args.len() != want && args.len() != want + 1 {
                            self.arity(m, args, want, span);
                            return Val::Poison;
                        }

                        let Some((sampler, uv)) =
                            self.sampler_and_uv(cx, g, &args[0], &args[1], args.get(want), span)
                        else {
                            return Val::Poison;
                        };
                        // [policy] Textures have one mip level, so SampleGrad samples level 0.
                        let lod = if meth == M::SampleLevel {
                            let Some(l) = self
                                .value(cx, &args[2])
                                .and_then(|v| self.coerce(cx, v, &Type::FLOAT, args[2].span))
                            else {
                                return Val::Poison;
                            };
                            l
                        } else {
                            for a in &args[2..want] {
                                let _ = self.value(cx, a);
                            }
                            cx.push(
                                ExprKind::Literal(ir::Literal::Float(0.0)),
                                Type::FLOAT,
                                span,
                            )
                        };
                        let f4 = Type::vec(ScalarKind::Float, 4);
                        let s = cx.push(
                            ExprKind::Sample {
                                texture: g,
                                sampler,
                                uv,
                                lod,
                            },
                            f4,
                            span,
                        );
                        let t = Type::vec(ScalarKind::Float, *n);
                        let s = if *n < 4 {
                            cx.push(ExprKind::Swizzle(s, (0..*n).collect()), t.clone(), span)
                        } else {
                            s
                        };
                        let rt = Type::vec(*k, *n);
                        let s = if *k != ScalarKind::Float {
                            cx.push(ExprKind::Convert(s), rt.clone(), span)
                        } else {
                            s
                        };
                        Val::Value(s, rt)
                    }
                    _ => unknown(self),
                }
            }
            R::Sampler | R::AccelerationStructure => unknown(self),
        }
    }

    fn interlocked(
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
    fn interlocked_compare(
        &mut self,
        cx: &mut FnCx,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let exchange = name.name.ends_with("Exchange");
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
    fn compare_exchange(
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
    fn atomic_dest(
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
    fn atomic_original(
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

impl Sema<'_> {
    fn ray_query_method(
        &mut self,
        cx: &mut FnCx,
        recv: Val,
        m: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let Some(op) = dxr_abi::RayQueryOp::from_name(&m.name) else {
            let names = dxr_abi::RayQueryOp::ALL.iter().map(|o| o.name());
            let hint = suggest(&m.name, names);
            self.error(
                Diagnostic::error(
                    "E0223",
                    m.span,
                    format!("`RayQuery` has no method `{}`", m.name),
                )
                .with_label("unknown method")
                .with_suggestion(hint),
            );
            return Val::Poison;
        };
        self.facts[cx.id.0 as usize]
            .intrinsics
            .push((Intrinsic::RayQuery, m.span));
        let Some((handle, _)) = self.use_value(cx, recv, span) else {
            return Val::Poison;
        };
        let (ret, kind) = (op.returns(), op.args());
        let mut out_args = Vec::new();
        let mut accel = None;
        let mut ray = None;
        match kind {
            dxr_abi::RayQueryArgs::None => {
                if !self.arity(m, args, 0, span) {
                    return Val::Poison;
                }
            }
            dxr_abi::RayQueryArgs::Float => {
                if !self.arity(m, args, 1, span) {
                    return Val::Poison;
                }
                let Some(t) = self
                    .value(cx, &args[0])
                    .and_then(|v| self.coerce(cx, v, &Type::FLOAT, args[0].span))
                else {
                    return Val::Poison;
                };
                out_args.push(t);
            }
            dxr_abi::RayQueryArgs::TraceRayInline => {
                if !self.arity(m, args, 4, span) {
                    return Val::Poison;
                }
                accel = match self.expr(cx, &args[0]) {
                    Val::Place(
                        ir::Place {
                            root: ir::PlaceRoot::Global(g),
                            ..
                        },
                        Type::Resource(ir::ResourceType::AccelerationStructure),
                    ) => Some(g),
                    Val::Poison => return Val::Poison,
                    _ => {
                        self.error(
                            Diagnostic::error(
                                "E0235",
                                args[0].span,
                                "the first argument must be a `RaytracingAccelerationStructure`",
                            )
                            .with_label("not an acceleration structure"),
                        );
                        return Val::Poison;
                    }
                };
                for a in &args[1..3] {
                    let Some(v) = self
                        .value(cx, a)
                        .and_then(|v| self.coerce(cx, v, &Type::UINT, a.span))
                    else {
                        return Val::Poison;
                    };
                    out_args.push(v);
                }
                ray = match self.expr(cx, &args[3]) {
                    Val::Place(p, Type::Struct(s)) if s == crate::types::RAY_DESC => Some(p),
                    Val::Poison => return Val::Poison,
                    _ => {
                        self.error(
                            Diagnostic::error(
                                "E0235",
                                args[3].span,
                                "the ray must be a `RayDesc` variable",
                            )
                            .with_label("not a RayDesc"),
                        );
                        return Val::Poison;
                    }
                };
            }
        }
        let result = value_type(ret)
            .filter(|t| *t != Type::Void)
            .map(|t| (cx.temp(t.clone()), t));
        cx.emit(
            ir::Stmt::RayQuery {
                handle: Some(handle),
                op: Some(op),
                args: out_args,
                accel,
                ray,
                result: result.as_ref().map(|r| r.0),
            },
            span,
        );
        match result {
            Some((l, t)) => Val::Place(ir::Place::root(ir::PlaceRoot::Local(l)), t),
            None => Val::Void,
        }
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
    /// `printf("format", args…)`: the format is checked against the arguments here, each
    /// argument lane is widened to the 64-bit word the runtime formats.
    fn printf(&mut self, cx: &mut FnCx, name: &ast::Ident, args: &[ast::Expr], span: Span) -> Val {
        use dxr_abi::printf::{Conv, Piece};
        let bad = |s: &mut Self, at: Span, msg: String, label: &str| {
            s.error(Diagnostic::error("E0252", at, msg).with_label(label.to_string()));
        };
        let Some(first) = args.first() else {
            self.error(arity_error(name, 1, 0, span));
            return Val::Poison;
        };
        let pieces = match &first.kind {
            ast::ExprKind::Str(f) => {
                match unescape(f).and_then(|f| Ok((dxr_abi::printf::parse(&f)?, f))) {
                    Ok((p, f)) => Some((f, p)),
                    Err(e) => {
                        bad(
                            self,
                            first.span,
                            format!("bad `printf` format: {e}"),
                            "this format",
                        );
                        None
                    }
                }
            }
            _ => {
                bad(
                    self,
                    first.span,
                    "the first argument of `printf` must be a string literal".into(),
                    "not a string",
                );
                None
            }
        };
        let Some((format, pieces)) = pieces else {
            for a in &args[1..] {
                let _ = self.value(cx, a);
            }
            return Val::Poison;
        };
        let specs: Vec<_> = pieces
            .iter()
            .filter_map(|p| match p {
                Piece::Arg(s) => Some(s),
                Piece::Text(_) => None,
            })
            .collect();
        if specs.len() != args.len() - 1 {
            bad(
                self,
                span,
                format!(
                    "the `printf` format has {} conversion{} but {} argument{} follow{}",
                    specs.len(),
                    if specs.len() == 1 { "" } else { "s" },
                    args.len() - 1,
                    if args.len() == 2 { "" } else { "s" },
                    if args.len() == 2 { "s" } else { "" }
                ),
                "format and arguments disagree",
            );
            return Val::Poison;
        }
        let mut lanes = Vec::new();
        let mut ok = true;
        for (spec, a) in specs.into_iter().zip(&args[1..]) {
            let Some((v, ty)) = self.value(cx, a) else {
                ok = false;
                continue;
            };
            let (Some(n), Some(k)) = (ty.components(), ty.scalar_kind()) else {
                let t = self.type_str(&ty);
                bad(
                    self,
                    a.span,
                    format!("`printf` prints scalars and vectors, not `{t}`"),
                    "cannot be printed",
                );
                ok = false;
                continue;
            };
            if n as usize != spec.lanes {
                let hint = if n > 1 {
                    format!(" (use `%v{n}…`)")
                } else {
                    String::new()
                };
                bad(
                    self,
                    a.span,
                    format!(
                        "this conversion prints {} value{} but the argument has {n} component{}{hint}",
                        spec.lanes,
                        if spec.lanes == 1 { "" } else { "s" },
                        if n == 1 { "" } else { "s" }
                    ),
                    "wrong number of components",
                );
                ok = false;
                continue;
            }
            let float_arg = matches!(k, ScalarKind::Float | ScalarKind::Double);
            if spec.conv.integer() == float_arg {
                let t = self.type_str(&ty);
                let want = if float_arg { "an integer" } else { "a float" };
                bad(
                    self,
                    a.span,
                    format!("this conversion takes {want}, not `{t}` (convert it explicitly)"),
                    "wrong type for the conversion",
                );
                ok = false;
                continue;
            }
            let (wide, same_width) = match spec.conv {
                Conv::Float(_) => (ScalarKind::Double, None),
                // As C does: a 32-bit value is reinterpreted at its width, then widened.
                Conv::Signed => (ScalarKind::Int64, Some(ScalarKind::Int)),
                _ => (ScalarKind::Uint64, Some(ScalarKind::Uint)),
            };
            for i in 0..n {
                let mut lane = if n == 1 {
                    v
                } else {
                    cx.push(ExprKind::Swizzle(v, vec![i]), Type::Scalar(k), a.span)
                };
                // Only 32-bit integers of the other signedness: `%u` of an int, `%d` of a uint.
                let flip = same_width
                    .filter(|w| *w != k && matches!(k, ScalarKind::Int | ScalarKind::Uint));
                if let Some(w) = flip {
                    lane = cx.push(ExprKind::Convert(lane), Type::Scalar(w), a.span);
                }
                lanes.push(cx.push(ExprKind::Convert(lane), Type::Scalar(wide), a.span));
            }
        }
        if !ok {
            return Val::Poison;
        }
        let index = match self.module.strings.iter().position(|s| *s == format) {
            Some(i) => i,
            None => {
                self.module.strings.push(format);
                self.module.strings.len() - 1
            }
        } as u32;
        cx.emit(
            ir::Stmt::Printf {
                format: index,
                args: lanes,
            },
            span,
        );
        Val::Void
    }
}

/// C's escapes in a string literal: `\n \t \r \0 \\ \" \' \a \b \f \v \xHH`.
fn unescape(s: &str) -> Result<String, String> {
    let mut out = String::new();
    let mut it = s.chars();
    while let Some(c) = it.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        let e = it.next().ok_or("a `\\` ends the string")?;
        out.push(match e {
            'n' => '\n',
            't' => '\t',
            'r' => '\r',
            '0' => '\0',
            'a' => '\u{7}',
            'b' => '\u{8}',
            'f' => '\u{c}',
            'v' => '\u{b}',
            '\\' | '"' | '\'' | '?' => e,
            'x' => {
                let hex: String = it
                    .clone()
                    .take_while(|c| c.is_ascii_hexdigit())
                    .take(2)
                    .collect();
                for _ in 0..hex.len() {
                    it.next();
                }
                let v = u8::from_str_radix(&hex, 16).map_err(|_| "`\\x` needs hex digits")?;
                v as char
            }
            other => return Err(format!("unknown escape `\\{other}`")),
        });
    }
    Ok(out)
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
}

impl Sema<'_> {
    /// A sampling method's `SamplerState` argument.
    fn sampler_arg(&mut self, cx: &mut FnCx, e: &ast::Expr) -> Option<ir::GlobalId> {
        match self.expr(cx, e) {
            Val::Place(
                ir::Place {
                    root: ir::PlaceRoot::Global(s),
                    ..
                },
                Type::Resource(ir::ResourceType::Sampler),
            ) => Some(s),
            Val::Poison => None,
            _ => {
                self.error(
                    Diagnostic::error(
                        "E0235",
                        e.span,
                        "the first argument must be a `SamplerState`",
                    )
                    .with_label("not a sampler"),
                );
                None
            }
        }
    }

    /// The `SamplerState` and float2 coordinates of a Texture2D sampling method, moved by the
    /// optional texel offset: uv + offset / (width, height).
    fn sampler_and_uv(
        &mut self,
        cx: &mut FnCx,
        texture: ir::GlobalId,
        sampler: &ast::Expr,
        uv: &ast::Expr,
        offset: Option<&ast::Expr>,
        span: Span,
    ) -> Option<(ir::GlobalId, ir::ExprId)> {
        use ir::ResourceInfo as I;
        let s = self.sampler_arg(cx, sampler)?;
        let f2 = Type::vec(ScalarKind::Float, 2);
        let mut uv = self
            .value(cx, uv)
            .and_then(|v| self.coerce(cx, v, &f2, uv.span))?;
        if let Some(off) = offset {
            let o = self
                .value(cx, off)
                .and_then(|v| self.coerce(cx, v, &Type::vec(ScalarKind::Int, 2), off.span))?;
            let o = cx.push(ExprKind::Convert(o), f2.clone(), span);
            let w = cx.push(ExprKind::ResourceInfo(texture, I::Width), Type::UINT, span);
            let h = cx.push(ExprKind::ResourceInfo(texture, I::Height), Type::UINT, span);
            let size = cx.push(
                ExprKind::Compose(vec![w, h]),
                Type::vec(ScalarKind::Uint, 2),
                span,
            );
            let size = cx.push(ExprKind::Convert(size), f2.clone(), span);
            let d = cx.push(
                ExprKind::Binary(ir::BinaryOp::Div, o, size),
                f2.clone(),
                span,
            );
            uv = cx.push(ExprKind::Binary(ir::BinaryOp::Add, uv, d), f2, span);
        }
        Some((s, uv))
    }
}

impl Sema<'_> {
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
            vals.push(self.expr(cx, a));
            spans.push(a.span);
        }
        (!vals.iter().any(|v| matches!(v, Val::Poison))).then_some((vals, spans))
    }
}
