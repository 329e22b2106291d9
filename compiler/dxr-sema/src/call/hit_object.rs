//! Shader execution reordering (SM 6.9): `dx::HitObject` (its static functions and methods)
//! and `dx::MaybeReorderThread`. A hit object is the built-in struct of
//! `dxr_abi::HIT_OBJECT_FIELDS`; getters load its fields, the rest are
//! [`ir::Stmt::HitObject`] host calls.

use super::*;
use dxr_abi::{HitObjectField, HitObjectOp, HIT_OBJECT_FIELDS, HIT_OBJECT_GETTERS};
use dxr_ir::ExprId;

fn field_type(f: HitObjectField) -> Type {
    match f {
        HitObjectField::Uint => Type::UINT,
        HitObjectField::Float => Type::FLOAT,
        HitObjectField::Float3 => Type::Vector(ScalarKind::Float, 3),
        HitObjectField::Float3x4 => Type::Matrix(ScalarKind::Float, 3, 4),
        HitObjectField::Words8 => Type::Array(Box::new(Type::UINT), 8),
    }
}

/// The static functions of `dx::HitObject`.
const STATICS: &[&str] = &["TraceRay", "FromRayQuery", "MakeMiss", "MakeNop", "Invoke"];

impl Sema<'_> {
    /// The built-in `dx::HitObject` struct, registered when first needed.
    pub(crate) fn hit_object_struct(&mut self) -> ir::StructId {
        if let Some(s) = self.hit_object {
            return s;
        }
        let id = ir::StructId(self.module.structs.len() as u32);
        self.module.structs.push(ir::StructDef {
            name: "dx::HitObject".into(),
            fields: HIT_OBJECT_FIELDS
                .iter()
                .map(|(n, f)| (n.to_string(), field_type(*f)))
                .collect(),
        });
        self.hit_object = Some(id);
        id
    }

    /// Makes the hit object at `place` a NOP: all zero (its matrices are stored as their
    /// difference from the identity, so zero reads as identity).
    pub(crate) fn make_nop(&mut self, cx: &mut FnCx, place: ir::Place, span: Span) {
        cx.emit(ir::Stmt::Zero(place), span);
    }

    /// Whether `t` is or holds a hit object (which HLSL keeps out of memory shared with
    /// other invocations and stages).
    pub(crate) fn holds_hit_object(&self, t: &Type) -> bool {
        match t {
            Type::Struct(s) => {
                Some(*s) == self.hit_object
                    || self
                        .module
                        .struct_def(*s)
                        .fields
                        .iter()
                        .any(|(_, f)| self.holds_hit_object(f))
            }
            Type::Array(e, _) => self.holds_hit_object(e),
            _ => false,
        }
    }

    /// E0257 when `t` holds a hit object; `what` says where it is.
    pub(crate) fn forbid_hit_object(&mut self, t: &Type, what: &str, span: Span) -> bool {
        if self.hit_object.is_none() || !self.holds_hit_object(t) {
            return false;
        }
        self.error(
            Diagnostic::error("E0257", span, format!("a `dx::HitObject` cannot be {what}"))
                .with_label("holds a hit object")
                .with_note("a hit object lives in one invocation's private memory (locals, parameters, return values); it cannot be stored in buffers, groupshared memory, constant buffers, payloads, attributes or callable parameters"),
        );
        true
    }

    /// The SER name `name` spells, without its `dx::`: `HitObject`, `HitObject::F` or
    /// `MaybeReorderThread`. They are in namespace `dx`; bare `HitObject` names it too
    /// (as DXC's SM 6.9 takes it) unless the file declares its own `HitObject` or targets an
    /// older shader model, where the name is free.
    pub(crate) fn ser_name<'n>(&self, name: &'n str) -> Option<&'n str> {
        let ser =
            |n: &str| n == "HitObject" || n == "MaybeReorderThread" || n.starts_with("HitObject::");
        if let Some(rest) = name.strip_prefix("dx::") {
            return ser(rest).then_some(rest);
        }
        if self.using_namespaces.iter().any(|u| u == "dx") && ser(name) {
            return Some(name);
        }
        let bare = name == "HitObject" || name.starts_with("HitObject::");
        let user = self.types.contains_key("HitObject");
        let old = self.shader_model.is_some_and(|m| m < (6, 9));
        (bare && !user && !old).then_some(name)
    }

    /// The value of predefined constant `i`, noting a shader model 6.9 one (E0258 before 6.9).
    pub(crate) fn builtin_constant(&mut self, i: u32, span: Span) -> u32 {
        let (name, v) = dxr_abi::CONSTANTS[i as usize];
        if super::is_sm69_constant(name) {
            self.require_sm69(name, span);
        }
        v
    }

    /// E0258 (once per file) when the target's shader model is older than 6.9.
    pub(crate) fn require_sm69(&mut self, what: &str, span: Span) {
        let Some(m) = self.shader_model.filter(|m| *m < (6, 9)) else {
            return;
        };
        if std::mem::replace(&mut self.reported_shader_model, true) {
            return;
        }
        self.error(
            Diagnostic::error(
                "E0258",
                span,
                format!(
                    "`{what}` needs shader model 6.9 (`-T lib_6_9`); the target is shader model {}.{}",
                    m.0, m.1
                ),
            )
            .with_label("DXR 1.2")
            .with_note("shader execution reordering (dx::HitObject, dx::MaybeReorderThread) and opacity micromaps (RAY_FLAG_FORCE_OMM_2_STATE, RAYQUERY_FLAG_*) came with shader model 6.9"),
        );
    }

    /// A call of `dx::HitObject::F(…)` or `dx::MaybeReorderThread(…)` (`ser` as
    /// [`Self::ser_name`] gives it).
    pub(super) fn ser_call(
        &mut self,
        cx: &mut FnCx,
        ser: &str,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let shown = format!("dx::{ser}");
        self.require_sm69(&shown, name.span);
        if ser == "MaybeReorderThread" {
            return self.maybe_reorder(cx, name, args, span);
        }
        let f = ser.strip_prefix("HitObject::").unwrap_or("");
        let intrinsic = match f {
            "TraceRay" => Intrinsic::HitObjectTraceRay,
            "FromRayQuery" => Intrinsic::HitObjectFromRayQuery,
            "MakeMiss" => Intrinsic::HitObjectMakeMiss,
            "MakeNop" => Intrinsic::HitObjectMakeNop,
            "Invoke" => Intrinsic::HitObjectInvoke,
            _ => {
                for a in args {
                    let _ = self.expr(cx, a);
                }
                let hint = suggest(f, STATICS.iter().copied());
                self.error(
                    Diagnostic::error(
                        "E0223",
                        name.span,
                        format!("`dx::HitObject` has no static function `{f}`"),
                    )
                    .with_label("unknown function")
                    .with_suggestion(hint),
                );
                return Val::Poison;
            }
        };
        self.facts_of(cx.id).intrinsics.push((intrinsic, name.span));
        let sid = self.hit_object_struct();
        let result = |cx: &mut FnCx| {
            let l = cx.temp(Type::Struct(sid));
            ir::Place::root(ir::PlaceRoot::Local(l))
        };
        let made = |p: ir::Place| Val::Place(p, Type::Struct(sid));
        // An operation that makes a hit object into a new temporary.
        let make = |cx: &mut FnCx, mut call: ir::HitObjectCall| {
            let p = result(cx);
            call.hit = Some(p.clone());
            cx.emit(ir::Stmt::HitObject(Box::new(call)), span);
            made(p)
        };
        match f {
            "MakeNop" => {
                if !self.arity(name, args, 0, span) {
                    return Val::Poison;
                }
                let p = result(cx);
                self.make_nop(cx, p.clone(), span);
                made(p)
            }
            "TraceRay" => {
                let Some(t) = self.trace_ray_operands(cx, name, args, span) else {
                    return Val::Poison;
                };
                let call = ir::HitObjectCall {
                    op: HitObjectOp::TraceRay,
                    hit: None,
                    accel: Some(t.accel),
                    args: vec![t.flags, t.mask, t.contribution, t.multiplier, t.miss],
                    ray: Some(t.ray),
                    data: Some((t.payload, t.payload_type)),
                    result: None,
                };
                make(cx, call)
            }
            "MakeMiss" => {
                if !self.arity(name, args, 3, span) {
                    return Val::Poison;
                }
                let mut words = Vec::new();
                for a in &args[..2] {
                    let Some(v) = self.uint_arg(cx, a) else {
                        return Val::Poison;
                    };
                    words.push(v);
                }
                let Some(ray) = self.ray_desc_arg(cx, &args[2], "the ray of `MakeMiss`") else {
                    return Val::Poison;
                };
                let call = ir::HitObjectCall {
                    op: HitObjectOp::MakeMiss,
                    hit: None,
                    accel: None,
                    args: words,
                    ray: Some(ray),
                    data: None,
                    result: None,
                };
                make(cx, call)
            }
            "FromRayQuery" => {
                if args.len() != 1 && args.len() != 3 {
                    self.error(arity_error(name, 1, args.len(), span).with_note(
                        "`FromRayQuery(query)` or `FromRayQuery(query, hitKind, attributes)`",
                    ));
                    return Val::Poison;
                }
                let q = match self.expr(cx, &args[0]) {
                    v @ (Val::Place(_, Type::RayQuery(_)) | Val::Value(_, Type::RayQuery(_))) => {
                        self.use_value(cx, v, args[0].span)
                    }
                    Val::Poison => None,
                    _ => {
                        self.error(
                            Diagnostic::error(
                                "E0235",
                                args[0].span,
                                "the first argument of `FromRayQuery` must be a `RayQuery`",
                            )
                            .with_label("not a RayQuery"),
                        );
                        None
                    }
                };
                let Some((q, _)) = q else {
                    return Val::Poison;
                };
                let mut words = vec![q];
                let mut data = None;
                if args.len() == 3 {
                    let Some(k) = self.uint_arg(cx, &args[1]) else {
                        return Val::Poison;
                    };
                    if let Some(k) = const_u32(cx, k).filter(|k| *k > 127) {
                        self.error(
                            Diagnostic::error(
                                "E0402",
                                args[1].span,
                                format!("hit kind {k} is outside 0..127"),
                            )
                            .with_label("user hit kinds are 0 to 127"),
                        );
                    }
                    words.push(k);
                    let Some(a) = self.attribute_arg(cx, &args[2], "the attributes") else {
                        return Val::Poison;
                    };
                    data = Some(a);
                } else {
                    let zero = cx.push(ExprKind::Literal(ir::Literal::Uint(0)), Type::UINT, span);
                    words.push(zero);
                }
                let call = ir::HitObjectCall {
                    op: HitObjectOp::FromRayQuery,
                    hit: None,
                    accel: None,
                    args: words,
                    ray: None,
                    data,
                    result: None,
                };
                make(cx, call)
            }
            _ => {
                // Invoke(hit, payload)
                if !self.arity(name, args, 2, span) {
                    return Val::Poison;
                }
                let hit = self.hit_object_arg(cx, &args[0], "the first argument of `Invoke`");
                let payload = self.payload_arg(cx, &args[1], "the payload of `Invoke`");
                let (Some(hit), Some(payload)) = (hit, payload) else {
                    return Val::Poison;
                };
                cx.emit(
                    ir::Stmt::HitObject(Box::new(ir::HitObjectCall {
                        op: HitObjectOp::Invoke,
                        hit: Some(hit),
                        accel: None,
                        args: Vec::new(),
                        ray: None,
                        data: Some(payload),
                        result: None,
                    })),
                    span,
                );
                Val::Void
            }
        }
    }

    /// `dx::MaybeReorderThread(hit)`, `(hit, hint, bits)` or `(hint, bits)`.
    fn maybe_reorder(
        &mut self,
        cx: &mut FnCx,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        self.facts_of(cx.id)
            .intrinsics
            .push((Intrinsic::MaybeReorderThread, name.span));
        let with_hit = match args.len() {
            1 | 3 => true,
            2 => false,
            n => {
                self.error(arity_error(name, 1, n, span).with_note(
                    "`MaybeReorderThread(hit)`, `(hit, coherenceHint, hintBits)` or `(coherenceHint, hintBits)`",
                ));
                return Val::Poison;
            }
        };
        let hit = if with_hit {
            match self.hit_object_arg(cx, &args[0], "the first argument of `MaybeReorderThread`") {
                Some(h) => Some(h),
                None => return Val::Poison,
            }
        } else {
            None
        };
        let rest = &args[with_hit as usize..];
        let mut words = vec![cx.push(
            ExprKind::Literal(ir::Literal::Uint(with_hit as u32)),
            Type::UINT,
            span,
        )];
        if rest.is_empty() {
            for _ in 0..2 {
                words.push(cx.push(ExprKind::Literal(ir::Literal::Uint(0)), Type::UINT, span));
            }
        }
        for a in rest {
            let Some(v) = self.uint_arg(cx, a) else {
                return Val::Poison;
            };
            words.push(v);
        }
        if let Some(b) = rest.get(1) {
            if let Some(n) = const_u32(cx, words[2]).filter(|n| *n > 32) {
                self.error(
                    Diagnostic::error(
                        "E0235",
                        b.span,
                        format!("{n} coherence hint bits: the hint has 32"),
                    )
                    .with_label("at most 32"),
                );
            }
        }
        cx.emit(
            ir::Stmt::HitObject(Box::new(ir::HitObjectCall {
                op: HitObjectOp::Reorder,
                hit,
                accel: None,
                args: words,
                ray: None,
                data: None,
                result: None,
            })),
            span,
        );
        Val::Void
    }

    /// A method call on a hit object at `place`.
    pub(super) fn hit_object_method(
        &mut self,
        cx: &mut FnCx,
        place: ir::Place,
        m: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        self.require_sm69(&format!("dx::HitObject::{}", m.name), m.span);
        self.facts_of(cx.id)
            .intrinsics
            .push((Intrinsic::HitObject, m.span));
        if let Some(g) = HIT_OBJECT_GETTERS.iter().find(|g| g.name == m.name) {
            if !self.arity(m, args, 0, span) {
                return Val::Poison;
            }
            let (_, shape) = HIT_OBJECT_FIELDS[g.field as usize];
            let mut fp = place;
            fp.path.push(ir::PlaceElem::Field(g.field));
            let mut load = cx.push(ExprKind::Load(fp), field_type(shape), span);
            if shape == HitObjectField::Float3x4 {
                // Stored as M − I: add the identity back.
                let t = field_type(shape);
                let id: Vec<ExprId> = (0..12)
                    .map(|i| {
                        let v = if i % 5 == 0 { 1.0 } else { 0.0 };
                        cx.push(ExprKind::Literal(ir::Literal::Float(v)), Type::FLOAT, span)
                    })
                    .collect();
                let id = cx.push(ExprKind::Compose(id), t.clone(), span);
                load = cx.push(ExprKind::Binary(ir::BinaryOp::Add, load, id), t, span);
            }
            let v = match g.name {
                "IsHit" | "IsMiss" | "IsNop" => {
                    let kind = match g.name {
                        "IsHit" => dxr_abi::hit_object_kind::HIT,
                        "IsMiss" => dxr_abi::hit_object_kind::MISS,
                        _ => dxr_abi::hit_object_kind::NOP,
                    };
                    let k = cx.push(ExprKind::Literal(ir::Literal::Uint(kind)), Type::UINT, span);
                    let e = cx.push(
                        ExprKind::Binary(ir::BinaryOp::Eq, load, k),
                        Type::BOOL,
                        span,
                    );
                    (e, Type::BOOL)
                }
                "GetObjectToWorld4x3" | "GetWorldToObject4x3" => {
                    let t = Type::Matrix(ScalarKind::Float, 4, 3);
                    let e = cx.push(
                        ExprKind::Math(MathFn::Transpose, vec![load]),
                        t.clone(),
                        span,
                    );
                    (e, t)
                }
                _ => (load, field_type(shape)),
            };
            return Val::Value(v.0, v.1);
        }
        match m.name.as_str() {
            "SetShaderTableIndex" | "LoadLocalRootTableConstant" => {
                if !self.arity(m, args, 1, span) {
                    return Val::Poison;
                }
                let set = m.name == "SetShaderTableIndex";
                if set && !self.writable(&place, span) {
                    return Val::Poison;
                }
                let Some(v) = self.uint_arg(cx, &args[0]) else {
                    return Val::Poison;
                };
                if !set {
                    if let Some(o) = const_u32(cx, v).filter(|o| o % 4 != 0) {
                        self.error(
                            Diagnostic::error(
                                "E0235",
                                args[0].span,
                                format!("root constant offset {o} is not a multiple of 4"),
                            )
                            .with_label("a byte offset of a 32-bit constant"),
                        );
                    }
                }
                let result = (!set).then(|| cx.temp(Type::UINT));
                cx.emit(
                    ir::Stmt::HitObject(Box::new(ir::HitObjectCall {
                        op: if set {
                            HitObjectOp::SetShaderTableIndex
                        } else {
                            HitObjectOp::LoadLocalRootTableConstant
                        },
                        hit: Some(place),
                        accel: None,
                        args: vec![v],
                        ray: None,
                        data: None,
                        result,
                    })),
                    span,
                );
                match result {
                    Some(l) => Val::Place(ir::Place::root(ir::PlaceRoot::Local(l)), Type::UINT),
                    None => Val::Void,
                }
            }
            "GetAttributes" => {
                // DXC's form: `hit.GetAttributes(attrs)` writes the struct.
                if !self.arity(m, args, 1, span) {
                    return Val::Poison;
                }
                let Some((a, s)) = self.attribute_arg(cx, &args[0], "the attributes") else {
                    return Val::Poison;
                };
                if !self.writable(&a, args[0].span) {
                    return Val::Poison;
                }
                self.get_attributes(cx, place, a.clone(), s, span);
                Val::Void
            }
            _ => {
                let mut names: Vec<&str> = HIT_OBJECT_GETTERS.iter().map(|g| g.name).collect();
                names.extend([
                    "SetShaderTableIndex",
                    "LoadLocalRootTableConstant",
                    "GetAttributes",
                ]);
                let hint = suggest(&m.name, names);
                self.error(
                    Diagnostic::error(
                        "E0223",
                        m.span,
                        format!("`dx::HitObject` has no method `{}`", m.name),
                    )
                    .with_label("unknown method")
                    .with_suggestion(hint),
                );
                Val::Poison
            }
        }
    }

    /// `hit.GetAttributes<T>()`: the attributes as a `T`.
    pub(super) fn hit_object_get_attributes_of(
        &mut self,
        cx: &mut FnCx,
        place: ir::Place,
        m: &ast::Ident,
        targs: &[ast::TemplateArg],
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        self.require_sm69("dx::HitObject::GetAttributes", m.span);
        self.facts_of(cx.id)
            .intrinsics
            .push((Intrinsic::HitObject, m.span));
        if m.name != "GetAttributes" || targs.len() != 1 || !args.is_empty() {
            self.error(
                Diagnostic::error(
                    "E0223",
                    m.span,
                    format!(
                        "`dx::HitObject` has no method template `{}` taking {} type argument(s) and {} argument(s)",
                        m.name,
                        targs.len(),
                        args.len()
                    ),
                )
                .with_label("only `GetAttributes<T>()`"),
            );
            return Val::Poison;
        }
        let s = match self.template_arg(&targs[0], false) {
            Some(TArg::Type(Type::Struct(s))) if self.is_attribute_struct(s) => s,
            Some(_) => {
                self.error(
                    Diagnostic::error(
                        "E0235",
                        m.span,
                        "`GetAttributes<T>` takes a user-defined attribute struct",
                    )
                    .with_label("not an attribute struct"),
                );
                return Val::Poison;
            }
            None => return Val::Poison,
        };
        let l = cx.temp(Type::Struct(s));
        let a = ir::Place::root(ir::PlaceRoot::Local(l));
        self.get_attributes(cx, place, a.clone(), s, span);
        Val::Place(a, Type::Struct(s))
    }

    fn get_attributes(
        &mut self,
        cx: &mut FnCx,
        hit: ir::Place,
        attrs: ir::Place,
        s: ir::StructId,
        span: Span,
    ) {
        cx.emit(
            ir::Stmt::HitObject(Box::new(ir::HitObjectCall {
                op: HitObjectOp::GetAttributes,
                hit: Some(hit),
                accel: None,
                args: Vec::new(),
                ray: None,
                data: Some((attrs, s)),
                result: None,
            })),
            span,
        );
    }

    fn is_attribute_struct(&self, s: ir::StructId) -> bool {
        s != RAY_DESC && Some(s) != self.hit_object
    }

    /// An attribute struct argument (built-in triangle attributes or a user struct) of at
    /// most 32 bytes; `what` names it in errors.
    pub(super) fn attribute_arg(
        &mut self,
        cx: &mut FnCx,
        a: &ast::Expr,
        what: &str,
    ) -> Option<(ir::Place, ir::StructId)> {
        let (p, s) = self.struct_arg(cx, a, what)?;
        if !self.is_attribute_struct(s) {
            self.error(
                Diagnostic::error(
                    "E0235",
                    a.span,
                    "the attributes must be an attribute struct",
                )
                .with_label("not an attribute struct"),
            );
            return None;
        }
        let size = self.module.size_of(&Type::Struct(s));
        if size > crate::check::MAX_ATTRIBUTE_BYTES {
            self.error(
                Diagnostic::error(
                    "E0306",
                    a.span,
                    format!(
                        "attribute structs may hold at most {} bytes; this one has {size}",
                        crate::check::MAX_ATTRIBUTE_BYTES
                    ),
                )
                .with_label("too large"),
            );
            return None;
        }
        Some((p, s))
    }

    /// A hit object argument: the place holding it.
    fn hit_object_arg(&mut self, cx: &mut FnCx, a: &ast::Expr, what: &str) -> Option<ir::Place> {
        match self.expr(cx, a) {
            Val::Place(p, Type::Struct(s)) if Some(s) == self.hit_object => Some(p),
            other => {
                self.wrong_arg(other, a.span, what, "a `dx::HitObject`", "not a hit object");
                None
            }
        }
    }

    /// A `RayDesc` variable.
    pub(super) fn ray_desc_arg(
        &mut self,
        cx: &mut FnCx,
        a: &ast::Expr,
        what: &str,
    ) -> Option<ir::Place> {
        match self.expr(cx, a) {
            Val::Place(p, Type::Struct(s)) if s == RAY_DESC => Some(p),
            other => {
                self.wrong_arg(other, a.span, what, "a `RayDesc`", "not a RayDesc variable");
                None
            }
        }
    }

    /// E0235: `what` must be `want` but is `got` (nothing more for a poisoned value).
    fn wrong_arg(&mut self, got: Val, span: Span, what: &str, want: &str, label: &str) {
        let found = match got {
            Val::Poison => return,
            Val::Place(_, t) | Val::Value(_, t) => self.type_str(&t),
            _ => "nothing".into(),
        };
        self.error(
            Diagnostic::error(
                "E0235",
                span,
                format!("{what} must be {want}, found `{found}`"),
            )
            .with_label(label.to_string()),
        );
    }
}
