//! Texture and buffer methods, read through the method table of `dxr-abi`.

use super::*;
use crate::FnTemplate;

impl<'a> Sema<'a> {
    /// A call of a function with resource parameters: the instance for the resources passed
    /// (each a binding, so the callee reads it directly); the other arguments go as usual.
    pub(super) fn resource_fn_call(
        &mut self,
        cx: &mut FnCx,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let Some((qname, fns)) = self.lookup_resource_fns(&name.name) else {
            return Val::Poison;
        };
        self.resource_overload_call(cx, &qname, &fns, name, args, span, None)
    }

    /// A call of a method with resource parameters on `receiver` (a struct place).
    pub(super) fn resource_method_call(
        &mut self,
        cx: &mut FnCx,
        fns: &[FnTemplate<'a>],
        receiver: (ir::Place, ir::StructId),
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let qname = format!("{}::{}", self.module.struct_def(receiver.1).name, name.name);
        self.resource_overload_call(cx, &qname, fns, name, args, span, Some(receiver))
    }

    /// The overload of `fns` whose parameter count fits (defaults included) and whose
    /// resource parameters get resources, instantiated for them and called.
    #[allow(clippy::too_many_arguments)]
    fn resource_overload_call(
        &mut self,
        cx: &mut FnCx,
        qname: &str,
        fns: &[FnTemplate<'a>],
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
        receiver: Option<(ir::Place, ir::StructId)>,
    ) -> Val {
        let Some((vals, spans)) = self.args_evaluated(cx, args, Vec::new(), Vec::new()) else {
            return Val::Poison;
        };
        for f in fns {
            let required = f.decl.params.iter().filter(|p| p.default.is_none()).count();
            if vals.len() > f.decl.params.len() || vals.len() < required {
                continue;
            }
            let mut bound = Vec::new();
            let mut by_value = Vec::new();
            let mut rest = Vec::new();
            let mut rest_spans = Vec::new();
            let mut fits = true;
            for ((p, v), s) in f.decl.params.iter().zip(&vals).zip(&spans) {
                // Overloads differ in their resources' kinds (`Texture2DArray` and
                // `RWTexture2DArray`): an argument must have its parameter's.
                if crate::is_resource_type_name(&p.ty.name.name) {
                    let n = self.diags.len();
                    let want = self.resolve_type(&p.ty);
                    self.diags.truncate(n);
                    let given = match v {
                        Val::Place(_, t) => Some(t),
                        _ => None,
                    };
                    if want.is_some() && given != want.as_ref() {
                        fits = false;
                        break;
                    }
                }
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
                    // A resource the caller holds in memory (a local, a field, what a function
                    // returned) or a run-time array element: passed as the binding it names.
                    (true, Val::Place(q, t @ Type::Resource(_))) => {
                        let place = match (q.root, q.path.is_empty()) {
                            (ir::PlaceRoot::Global(g), true) => {
                                let tmp = cx.temp(t.clone());
                                let local = ir::Place::root(ir::PlaceRoot::Local(tmp));
                                let slot = cx.push(ExprKind::ResourceSlot(g), Type::UINT, *s);
                                cx.emit(ir::Stmt::Store(local.clone(), slot), *s);
                                local
                            }
                            _ => q.clone(),
                        };
                        by_value.push(p.name.name.clone());
                        rest.push(Val::Place(place, t.clone()));
                        rest_spans.push(*s);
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
            let this = receiver.as_ref().map(|(_, sid)| *sid);
            let Some(fid) = self.instantiate_with_resources(qname, f, bound, by_value, this) else {
                return Val::Poison;
            };
            // The receiver of a method is the hidden first argument.
            if let Some((place, sid)) = &receiver {
                rest.insert(0, Val::Place(place.clone(), Type::Struct(*sid)));
                rest_spans.insert(0, name.span);
            }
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
}

/// Resource methods of HLSL outside the subset: named in an E0211 error, not "unknown".
/// The channel a `Gather*`/`GatherCmp*` method reads (red for the plain forms).
fn gather_channel(m: dxr_abi::ResourceMethod) -> u8 {
    use dxr_abi::ResourceMethod as M;
    match m {
        M::GatherGreen | M::GatherCmpGreen => 1,
        M::GatherBlue | M::GatherCmpBlue => 2,
        M::GatherAlpha | M::GatherCmpAlpha => 3,
        _ => 0,
    }
}

/// The method-table class of a resource type.
pub(super) fn resource_class(rt: &ir::ResourceType) -> dxr_abi::ResourceClasses {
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
pub(super) fn atomic_method(m: dxr_abi::ResourceMethod) -> Option<ir::AtomicOp> {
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
    pub(super) fn method_usable(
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
                    .with_note("use SampleLevel (or SampleGrad) with an explicit level; compute-shader derivatives (SM 6.6) are not simulated"),
                );
                false
            }
            _ => true,
        }
    }

    /// E0223 for a method the resource does not have, with the nearest of its methods.
    pub(super) fn unknown_method(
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

    pub(super) fn unsupported_method(&mut self, m: &ast::Ident) -> Val {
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

    pub(super) fn get_dimensions(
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
    pub(super) fn layered_texture_method(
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
        if shape == S::Tex2DMS && !matches!(meth, M::Load | M::GetDimensions) {
            // Multisampled textures are read by sample, never filtered.
            let rt = ir::ResourceType::Texture(shape, k, n, rw);
            return self.unknown_method(&rt, m, dxr_abi::ResourceClasses(0));
        }
        match meth {
            // `Load(int2 xy, int sample)`: the samples are the layers (a bound texture has one;
            // another sample index reads 0).
            M::Load if shape == S::Tex2DMS => {
                if args.len() != 2 {
                    self.arity(m, args, 2, span);
                    return Val::Poison;
                }
                let i2 = Type::vec(ScalarKind::Int, 2);
                let xy = self
                    .value(cx, &args[0])
                    .and_then(|v| self.coerce(cx, v, &i2, args[0].span));
                let sample = self
                    .value(cx, &args[1])
                    .and_then(|v| self.coerce(cx, v, &Type::INT, args[1].span));
                let (Some(xy), Some(sample)) = (xy, sample) else {
                    return Val::Poison;
                };
                let xy = cx.push(ExprKind::Convert(xy), Type::vec(ScalarKind::Uint, 2), span);
                let sample = cx.push(ExprKind::Convert(sample), Type::UINT, span);
                let x = cx.push(ExprKind::Swizzle(xy, vec![0]), Type::UINT, span);
                let xy2 = cx.clone_expr(xy);
                let y = cx.push(ExprKind::Swizzle(xy2, vec![1]), Type::UINT, span);
                let xyz = cx.push(ExprKind::Compose(vec![x, y, sample]), u3.clone(), span);
                let t = Type::vec(k, n);
                Val::Value(cx.push(ExprKind::TextureLoad(g, xyz), t.clone(), span), t)
            }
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
                    // Texture2DMS: width, height, sample count.
                    S::Tex2DArray | S::Tex3D | S::Tex2DMS => &[I::Width, I::Height, I::Depth],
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
                self.sample_level(
                    cx,
                    (g, sampler, uv),
                    meth == M::SampleLevel,
                    &args[2..],
                    (k, n),
                    span,
                )
            }
            // [policy] Gather reads one 2D level; arrays and cubes are outside the subset.
            M::Gather
            | M::GatherRed
            | M::GatherGreen
            | M::GatherBlue
            | M::GatherAlpha
            | M::GatherCmp
            | M::GatherCmpRed
            | M::GatherCmpGreen
            | M::GatherCmpBlue
            | M::GatherCmpAlpha
            | M::SampleCmpLevelZero
            | M::SampleCmpLevel => self.unsupported_method(m),
            _ => {
                let rt = ir::ResourceType::Texture(shape, k, n, rw);
                let class = resource_class(&rt);
                self.unknown_method(&rt, m, class)
            }
        }
    }

    pub(super) fn resource_method(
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
                        let channel = gather_channel(meth);
                        let t = Type::vec(*k, 4);
                        let e = ExprKind::Gather {
                            texture: g,
                            sampler,
                            uv,
                            channel,
                            compare: None,
                        };
                        Val::Value(cx.push(e, t.clone(), span), t)
                    }
                    // Comparison sampling: `(sampler, uv, reference[, offset])`, and
                    // SampleCmpLevel's level before the offset (textures have one level).
                    M::GatherCmp
                    | M::GatherCmpRed
                    | M::GatherCmpGreen
                    | M::GatherCmpBlue
                    | M::GatherCmpAlpha
                    | M::SampleCmpLevelZero
                    | M::SampleCmpLevel => {
                        let want = if meth == M::SampleCmpLevel { 4 } else { 3 };
                        if args.len() != want && args.len() != want + 1 {
                            self.arity(m, args, want, span);
                            return Val::Poison;
                        }
                        let Some((sampler, uv)) =
                            self.sampler_and_uv(cx, g, &args[0], &args[1], args.get(want), span)
                        else {
                            return Val::Poison;
                        };
                        let Some(compare) = self
                            .value(cx, &args[2])
                            .and_then(|v| self.coerce(cx, v, &Type::FLOAT, args[2].span))
                        else {
                            return Val::Poison;
                        };
                        if meth == M::SampleCmpLevel {
                            let _ = self
                                .value(cx, &args[3])
                                .and_then(|v| self.coerce(cx, v, &Type::FLOAT, args[3].span));
                        }
                        if matches!(meth, M::SampleCmpLevelZero | M::SampleCmpLevel) {
                            let e = ExprKind::SampleCmp {
                                texture: g,
                                sampler,
                                uv,
                                compare,
                            };
                            return Val::Value(cx.push(e, Type::FLOAT, span), Type::FLOAT);
                        }
                        let channel = gather_channel(meth);
                        let t = Type::vec(ScalarKind::Float, 4);
                        let e = ExprKind::Gather {
                            texture: g,
                            sampler,
                            uv,
                            channel,
                            compare: Some(compare),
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
                        let level = meth == M::SampleLevel;
                        self.sample_level(
                            cx,
                            (g, sampler, uv),
                            level,
                            &args[2..want],
                            (*k, *n),
                            span,
                        )
                    }
                    _ => unknown(self),
                }
            }
            R::Sampler | R::AccelerationStructure => unknown(self),
        }
    }

    /// `SampleLevel` / `SampleGrad` once the texture, sampler and coordinates are known:
    /// `rest` is the level, or SampleGrad's gradients (evaluated, then unused: [policy]
    /// textures have one mip level, so SampleGrad samples level 0); the float4 sample becomes
    /// the texel type `k`×`n`.
    #[allow(clippy::too_many_arguments)]
    fn sample_level(
        &mut self,
        cx: &mut FnCx,
        (texture, sampler, uv): (ir::GlobalId, ir::GlobalId, ir::ExprId),
        level: bool,
        rest: &[ast::Expr],
        (k, n): (ScalarKind, u8),
        span: Span,
    ) -> Val {
        let lod = if level {
            let Some(l) = self
                .value(cx, &rest[0])
                .and_then(|v| self.coerce(cx, v, &Type::FLOAT, rest[0].span))
            else {
                return Val::Poison;
            };
            l
        } else {
            for a in rest {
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
                texture,
                sampler,
                uv,
                lod,
            },
            f4,
            span,
        );
        let t = Type::vec(ScalarKind::Float, n);
        let s = if n < 4 {
            cx.push(ExprKind::Swizzle(s, (0..n).collect()), t, span)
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

    /// A sampling method's `SamplerState` argument.
    pub(super) fn sampler_arg(&mut self, cx: &mut FnCx, e: &ast::Expr) -> Option<ir::GlobalId> {
        match self.expr(cx, e) {
            // A binding, or a sampler held in memory (a local, a field, what a function
            // returned): bound through an alias.
            Val::Place(p, Type::Resource(rt @ ir::ResourceType::Sampler)) => {
                Some(self.materialize_resource(cx, p, &rt, e.span))
            }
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
    pub(super) fn sampler_and_uv(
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
