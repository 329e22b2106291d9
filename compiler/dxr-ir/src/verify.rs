//! The IR's invariants, checked in one place.
//!
//! Sema promises that a module it lowered without errors is well formed; code generation relies
//! on it and does not check again. [`verify`] states that promise as rules and checks them. The
//! compiler runs it after sema in debug builds (so every test case goes through it), and a
//! violation is an internal error, never a crash in code generation.
//!
//! The invariants:
//! 1. **Ids in range.** Every struct, global, function, local, parameter, expression and string
//!    id names an existing item; entry points, `static_init` and `const_init` name functions;
//!    constant buffers list constant-buffer fields.
//! 2. **Expressions are trees.** Each expression of a function is used by at most one parent
//!    (an expression, a place step or a statement), once.
//! 3. **Places type-check.** Each step applies to the type it steps into: a field of a struct,
//!    an element of an array, buffer, vector or matrix, components or a lane of a vector, a
//!    texel of a texture, a word of a byte-address buffer, the base of a struct; components
//!    are the last step (a swizzle of a swizzle is one selection). A resource
//!    binding is memory only through an element (its slot is `ResourceSlot`); a resource
//!    variable (a resource in a local or a struct field) holds its binding slot as a `uint`.
//! 4. **Expressions type-check.** A literal has its kind's type; the operands of a binary
//!    operator have one type (its result type, or bool of its shape for comparisons); a load has
//!    its place's type; swizzles pick existing lanes; `select` arms have the result type.
//! 5. **Resources where resources go.** TraceRay and TraceRayInline name acceleration
//!    structures, sampling names a sampled texture and a sampler, texel loads and stores name
//!    textures (stores writable ones), raw loads and stores byte-address buffers, counters
//!    structured buffers.
//! 6. **Control flow.** `break` and `continue` stand inside a loop; a function returns a value
//!    exactly when its return type is one (aggregates and resources through `ReturnAggregate`),
//!    of that type;
//!    an `if` condition is a bool.
//! 7. **Calls.** One argument per parameter; a call's result local has the callee's return type.
//! 8. **Stores.** A store writes a value of its place's type; a copy joins two places of one type.

use crate::*;

/// One broken invariant.
#[derive(Clone, Debug, PartialEq)]
pub struct VerifyError {
    /// The function it is in (empty for module-level rules).
    pub function: String,
    /// What is wrong.
    pub message: String,
    /// Where, when it is in a function.
    pub span: Option<Span>,
}

impl std::fmt::Display for VerifyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.function.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "in `{}`: {}", self.function, self.message)
        }
    }
}

/// Checks the invariants listed in this module's documentation; returns every violation.
pub fn verify(m: &Module) -> Vec<VerifyError> {
    let mut errors = Vec::new();
    let module_error = |errors: &mut Vec<VerifyError>, message: String| {
        errors.push(VerifyError {
            function: String::new(),
            message,
            span: None,
        })
    };
    let nf = m.functions.len();
    for e in &m.entries {
        if e.func.0 as usize >= nf {
            module_error(&mut errors, format!("entry `{}` names no function", e.name));
        }
    }
    for (what, f) in [("static_init", m.static_init), ("const_init", m.const_init)] {
        if f.is_some_and(|f| f.0 as usize >= nf) {
            module_error(&mut errors, format!("`{what}` names no function"));
        }
    }
    for cb in &m.cbuffers {
        for g in &cb.fields {
            let ok = m
                .globals
                .get(g.0 as usize)
                .is_some_and(|g| matches!(g.kind, GlobalKind::CBufferField { .. }));
            if !ok {
                module_error(
                    &mut errors,
                    format!(
                        "constant buffer `{}` lists a global that is not its field",
                        cb.name
                    ),
                );
            }
        }
    }
    for f in &m.functions {
        let mut v = Verifier {
            m,
            f,
            uses: vec![0; f.exprs.len()],
            errors: &mut errors,
            span: f.span,
            loops: 0,
        };
        v.block(&f.body);
        for (i, n) in std::mem::take(&mut v.uses).into_iter().enumerate() {
            if n > 1 {
                let span = f.exprs[i].span;
                v.error_at(span, format!("expression e{i} has {n} parents"));
            }
        }
    }
    errors
}

struct Verifier<'a> {
    m: &'a Module,
    f: &'a Function,
    /// Parents of each expression, counted.
    uses: Vec<u32>,
    errors: &'a mut Vec<VerifyError>,
    /// The statement being checked.
    span: Span,
    /// Loops around it.
    loops: u32,
}

impl Verifier<'_> {
    fn error(&mut self, message: String) {
        let span = self.span;
        self.error_at(span, message);
    }

    fn error_at(&mut self, span: Span, message: String) {
        self.errors.push(VerifyError {
            function: self.f.name.clone(),
            message,
            span: Some(span),
        });
    }

    fn global(&mut self, g: GlobalId) -> Option<&GlobalKind> {
        match self.m.globals.get(g.0 as usize) {
            Some(g) => Some(&g.kind),
            None => {
                self.error(format!("global g{} does not exist", g.0));
                None
            }
        }
    }

    /// The resource type of global `g`, or an error naming `what` needs it.
    fn resource(&mut self, g: GlobalId, what: &str) -> Option<ResourceType> {
        match self.global(g) {
            Some(GlobalKind::Resource { ty, .. }) => Some(ty.clone()),
            Some(_) => {
                self.error(format!(
                    "{what} names global g{}, which is not a resource",
                    g.0
                ));
                None
            }
            None => None,
        }
    }

    fn expect_resource(&mut self, g: GlobalId, what: &str, ok: impl Fn(&ResourceType) -> bool) {
        if let Some(rt) = self.resource(g, what) {
            if !ok(&rt) {
                self.error(format!("{what} names global g{} of type {rt:?}", g.0));
            }
        }
    }

    fn struct_id(&mut self, s: StructId) {
        if s.0 as usize >= self.m.structs.len() {
            self.error(format!("struct s{} does not exist", s.0));
        }
    }

    fn local(&mut self, l: LocalId) -> Option<Type> {
        match self.f.locals.get(l.0 as usize) {
            Some(l) => Some(l.ty.clone()),
            None => {
                self.error(format!("local l{} does not exist", l.0));
                None
            }
        }
    }

    fn block(&mut self, b: &Block) {
        for (s, span) in b {
            self.span = *span;
            self.stmt(s);
        }
    }

    /// Uses expression `e` once (invariant 2) and returns its type.
    fn expr(&mut self, e: ExprId) -> Option<Type> {
        let Some(expr) = self.f.exprs.get(e.0 as usize) else {
            self.error(format!("expression e{} does not exist", e.0));
            return None;
        };
        self.uses[e.0 as usize] += 1;
        if self.uses[e.0 as usize] > 1 {
            // Reported once per expression at the end; its children were checked already.
            return Some(expr.ty.clone());
        }
        let span = self.span;
        self.span = expr.span;
        self.expr_kind(&expr.kind, &expr.ty);
        self.span = span;
        Some(expr.ty.clone())
    }

    fn expr_kind(&mut self, kind: &ExprKind, ty: &Type) {
        use ExprKind as K;
        match kind {
            K::Literal(l) => {
                let k = match l {
                    Literal::Bool(_) => ScalarKind::Bool,
                    Literal::Int(_) => ScalarKind::Int,
                    Literal::Uint(_) => ScalarKind::Uint,
                    Literal::Float(_) => ScalarKind::Float,
                    Literal::Int64(_) => ScalarKind::Int64,
                    Literal::Uint64(_) => ScalarKind::Uint64,
                    Literal::Double(_) => ScalarKind::Double,
                };
                if *ty != Type::Scalar(k) {
                    self.error(format!("a {} literal typed {ty:?}", k.name()));
                }
            }
            K::Load(p) => {
                if let Some(pt) = self.place(p) {
                    if !same_value_type(&pt, ty) {
                        self.error(format!("a load of a {pt:?} place typed {ty:?}"));
                    }
                }
            }
            K::Compose(parts) => {
                for p in parts {
                    self.expr(*p);
                }
            }
            K::Splat(x) | K::Convert(x) | K::MatrixResize(x) => {
                self.expr(*x);
            }
            K::Swizzle(x, lanes) => {
                if let Some(t) = self.expr(*x) {
                    let n = match t {
                        Type::Scalar(_) => 1,
                        Type::Vector(_, n) => n,
                        _ => {
                            self.error(format!("a swizzle of a {t:?}"));
                            return;
                        }
                    };
                    if lanes.iter().any(|l| *l >= n) {
                        self.error(format!("swizzle {lanes:?} of a {n}-lane value"));
                    }
                    if ty.components() != Some(lanes.len() as u8) {
                        self.error(format!("a {}-lane swizzle typed {ty:?}", lanes.len()));
                    }
                }
            }
            K::Unary(op, x) => {
                if let Some(t) = self.expr(*x) {
                    if *op != UnaryOp::Not && t != *ty {
                        self.error(format!("{op:?} of a {t:?} typed {ty:?}"));
                    }
                }
            }
            K::Binary(op, a, b) => {
                let (ta, tb) = (self.expr(*a), self.expr(*b));
                let (Some(ta), Some(tb)) = (ta, tb) else {
                    return;
                };
                use BinaryOp as B;
                match op {
                    B::Shl | B::Shr => {
                        if ta != *ty {
                            self.error(format!("{} of a {ta:?} typed {ty:?}", op.name()));
                        }
                    }
                    B::LogicalAnd | B::LogicalOr => {}
                    _ if op.is_comparison() => {
                        if ta != tb {
                            self.error(format!("{} of {ta:?} and {tb:?}", op.name()));
                        }
                        if ty.scalar_kind() != Some(ScalarKind::Bool) {
                            self.error(format!("a comparison typed {ty:?}"));
                        }
                    }
                    _ => {
                        if ta != tb || ta != *ty {
                            self.error(format!("{} of {ta:?} and {tb:?} typed {ty:?}", op.name()));
                        }
                    }
                }
            }
            K::Select(c, a, b) => {
                self.expr(*c);
                for x in [a, b] {
                    if let Some(t) = self.expr(*x) {
                        if t != *ty {
                            self.error(format!("a select arm of type {t:?} typed {ty:?}"));
                        }
                    }
                }
            }
            K::Math(_, args) => {
                for a in args {
                    self.expr(*a);
                }
            }
            K::SystemValue(i) => {
                if i.info().kind != dxr_abi::IntrinsicKind::SystemValue {
                    self.error(format!("`{}` read as a system value", i.name()));
                }
            }
            K::TextureLoad(g, c) => {
                self.expect_resource(*g, "a texel load", is_texture);
                self.expr(*c);
            }
            K::ResourceInfo(g, _) | K::ResourceSlot(g) => {
                self.resource(*g, "a resource query");
            }
            K::RawLoad(g, a) => {
                self.expect_resource(*g, "a raw load", |r| {
                    matches!(r, ResourceType::ByteAddress { .. })
                });
                self.expr(*a);
            }
            K::Gather {
                texture,
                sampler,
                uv,
                compare,
                ..
            } => {
                self.sampling(*texture, *sampler);
                self.expr(*uv);
                if let Some(c) = compare {
                    self.expr(*c);
                }
            }
            K::SampleCmp {
                texture,
                sampler,
                uv,
                compare,
            } => {
                self.sampling(*texture, *sampler);
                self.expr(*uv);
                self.expr(*compare);
            }
            K::Sample {
                texture,
                sampler,
                uv,
                lod,
            } => {
                self.sampling(*texture, *sampler);
                self.expr(*uv);
                self.expr(*lod);
            }
        }
    }

    fn sampling(&mut self, texture: GlobalId, sampler: GlobalId) {
        self.expect_resource(texture, "sampling", |r| {
            matches!(
                r,
                ResourceType::Texture2D(..) | ResourceType::Texture(_, _, _, false)
            )
        });
        self.expect_resource(sampler, "a sampler argument", |r| {
            matches!(r, ResourceType::Sampler)
        });
    }

    /// The type a place denotes (invariant 3); its index expressions are used.
    fn place(&mut self, p: &Place) -> Option<Type> {
        let mut ty = match p.root {
            PlaceRoot::Local(l) => self.local(l)?,
            PlaceRoot::Param(i) => match self.f.params.get(i as usize) {
                Some(p) => p.ty.clone(),
                None => {
                    self.error(format!("parameter {i} does not exist"));
                    return None;
                }
            },
            PlaceRoot::Global(g) => match self.global(g)? {
                GlobalKind::CBufferField { ty, .. }
                | GlobalKind::Static { ty, .. }
                | GlobalKind::Constant { ty, .. }
                | GlobalKind::GroupShared { ty, .. } => ty.clone(),
                GlobalKind::Resource { ty, .. } => Type::Resource(ty.clone()),
            },
        };
        if let (PlaceRoot::Global(g), Type::Resource(rt), true) = (p.root, &ty, p.path.is_empty()) {
            // A binding is memory only through an element; its slot is `ResourceSlot`.
            self.error(format!(
                "resource binding g{} ({rt:?}) used as a memory place",
                g.0
            ));
            return None;
        }
        for (i, step) in p.path.iter().enumerate() {
            ty = match (step, ty) {
                (PlaceElem::Texel(c), Type::Resource(rt)) if i == 0 && is_texture(&rt) => {
                    self.expr(*c);
                    match rt {
                        ResourceType::RwTexture2D(k, n)
                        | ResourceType::Texture2D(k, n)
                        | ResourceType::Texture(_, k, n, _) => Type::vec(k, n),
                        _ => return None,
                    }
                }
                (PlaceElem::Byte(o), Type::Resource(ResourceType::ByteAddress { .. }))
                    if i == 0 =>
                {
                    self.expr(*o);
                    Type::UINT
                }
                (PlaceElem::Base(b), Type::Struct(_)) => {
                    self.struct_id(*b);
                    Type::Struct(*b)
                }
                (PlaceElem::Field(f), Type::Struct(s)) => {
                    match self
                        .m
                        .structs
                        .get(s.0 as usize)
                        .map(|d| d.fields.get(*f as usize))
                    {
                        Some(Some((_, t))) => t.clone(),
                        _ => {
                            self.error(format!("field {f} of struct s{}, which has none", s.0));
                            return None;
                        }
                    }
                }
                (PlaceElem::Index(ix) | PlaceElem::Lane(ix), t) => {
                    self.expr(*ix);
                    match t {
                        Type::Array(elem, _) => *elem,
                        Type::Matrix(k, _, c) => Type::vec(k, c),
                        Type::Vector(k, _) => Type::Scalar(k),
                        Type::Resource(ResourceType::Buffer { elem, .. }) if i == 0 => *elem,
                        t => {
                            self.error(format!("an element of a {t:?}"));
                            return None;
                        }
                    }
                }
                (PlaceElem::Components(c), t) => {
                    let (k, n) = match t {
                        Type::Scalar(k) => (k, 1),
                        Type::Vector(k, n) => (k, n),
                        t => {
                            self.error(format!("components of a {t:?}"));
                            return None;
                        }
                    };
                    if c.iter().any(|l| *l >= n) {
                        self.error(format!("components {c:?} of a {n}-lane value"));
                    }
                    if i + 1 != p.path.len() {
                        self.error("a `Components` step that is not the last".to_string());
                    }
                    Type::vec(k, c.len() as u8)
                }
                (step, t) => {
                    self.error(format!("place step {step:?} applied to a {t:?}"));
                    return None;
                }
            };
        }
        Some(ty)
    }

    fn store_types(&mut self, place: Option<Type>, value: Option<Type>, what: &str) {
        if let (Some(p), Some(v)) = (place, value) {
            if !same_value_type(&p, &v) {
                self.error(format!("{what} of a {v:?} into a {p:?} place"));
            }
        }
    }

    fn stmt(&mut self, s: &Stmt) {
        match s {
            Stmt::Store(p, e) => {
                let pt = self.place(p);
                let et = self.expr(*e);
                self.store_types(pt, et, "a store");
            }
            Stmt::Copy(a, b) => {
                let (ta, tb) = (self.place(a), self.place(b));
                self.store_types(ta, tb, "a copy");
            }
            Stmt::Zero(p) => {
                self.place(p);
            }
            Stmt::If(c, a, b) => {
                if let Some(t) = self.expr(*c) {
                    if t != Type::BOOL {
                        self.error(format!("an `if` condition of type {t:?}"));
                    }
                }
                self.block(a);
                self.block(b);
            }
            Stmt::Loop(body, step) => {
                self.loops += 1;
                self.block(body);
                self.block(step);
                self.loops -= 1;
            }
            Stmt::Break | Stmt::Continue => {
                if self.loops == 0 {
                    self.error("`break` or `continue` outside a loop".into());
                }
            }
            Stmt::Return(v) => {
                let ret = self.f.ret.clone();
                match v {
                    Some(e) => {
                        if let Some(t) = self.expr(*e) {
                            if t != ret {
                                self.error(format!("a return of a {t:?} from a {ret:?} function"));
                            }
                        }
                    }
                    None if ret != Type::Void => {
                        self.error(format!("a return without a value from a {ret:?} function"))
                    }
                    None => {}
                }
            }
            Stmt::ReturnAggregate(p) => {
                let ret = self.f.ret.clone();
                // A resource returns as its binding slot, through the return slot too.
                if !matches!(ret, Type::Struct(_) | Type::Array(..) | Type::Resource(_)) {
                    self.error(format!("an aggregate return from a {ret:?} function"));
                }
                if let Some(t) = self.place(p) {
                    if t != ret {
                        self.error(format!("a return of a {t:?} from a {ret:?} function"));
                    }
                }
            }
            Stmt::BindResource { index, .. } => {
                self.expr(*index);
            }
            Stmt::Call(fid, args, result) => {
                let Some(callee) = self.m.functions.get(fid.0 as usize) else {
                    self.error(format!(
                        "a call of function f{}, which does not exist",
                        fid.0
                    ));
                    return;
                };
                if args.len() != callee.params.len() {
                    self.error(format!(
                        "a call of `{}` with {} arguments for {} parameters",
                        callee.name,
                        args.len(),
                        callee.params.len()
                    ));
                }
                for a in args {
                    match a {
                        Arg::Value(e) => {
                            self.expr(*e);
                        }
                        Arg::Aggregate(p) | Arg::Ref(p) => {
                            self.place(p);
                        }
                    }
                }
                if let Some(l) = result {
                    if let Some(t) = self.local(*l) {
                        if t != callee.ret {
                            self.error(format!(
                                "the result of `{}` ({:?}) goes to a {t:?} local",
                                callee.name, callee.ret
                            ));
                        }
                    }
                }
            }
            Stmt::TraceRay(t) => {
                self.expect_resource(t.accel, "TraceRay", |r| {
                    matches!(r, ResourceType::AccelerationStructure)
                });
                for e in [t.flags, t.mask, t.contribution, t.multiplier, t.miss] {
                    self.expr(e);
                }
                self.place(&t.ray);
                self.place(&t.payload);
                self.struct_id(t.payload_type);
            }
            Stmt::TextureStore(g, c, v) => {
                self.expect_resource(*g, "a texel store", |r| {
                    matches!(
                        r,
                        ResourceType::RwTexture2D(..) | ResourceType::Texture(_, _, _, true)
                    )
                });
                self.expr(*c);
                self.expr(*v);
            }
            Stmt::RawStore(g, a, v) => {
                self.expect_resource(*g, "a raw store", |r| {
                    matches!(r, ResourceType::ByteAddress { writable: true })
                });
                self.expr(*a);
                self.expr(*v);
            }
            Stmt::Atomic(_, p, v, old) => {
                self.place(p);
                self.expr(*v);
                if let Some(o) = old {
                    self.place(o);
                }
            }
            Stmt::AtomicCompareExchange(p, c, v, old) => {
                self.place(p);
                self.expr(*c);
                self.expr(*v);
                if let Some(o) = old {
                    self.place(o);
                }
            }
            Stmt::Barrier { .. } | Stmt::IgnoreHit | Stmt::AcceptHitAndEndSearch => {}
            Stmt::Printf { format, args } => {
                if *format as usize >= self.m.strings.len() {
                    self.error(format!("printf format #{format} does not exist"));
                }
                for a in args {
                    self.expr(*a);
                }
            }
            Stmt::CounterAdd { buffer, old, .. } => {
                self.expect_resource(*buffer, "a buffer counter", |r| {
                    matches!(r, ResourceType::Buffer { .. })
                });
                self.local(*old);
            }
            Stmt::ReportHit {
                t,
                kind,
                attributes,
                attr_type,
                result,
            } => {
                self.expr(*t);
                self.expr(*kind);
                self.place(attributes);
                self.struct_id(*attr_type);
                self.local(*result);
            }
            Stmt::RayQuery {
                handle,
                op,
                args,
                accel,
                ray,
                result,
            } => {
                if let Some(h) = handle {
                    self.expr(*h);
                }
                for a in args {
                    self.expr(*a);
                }
                let inline = *op == Some(dxr_abi::RayQueryOp::TraceRayInline);
                if inline != (accel.is_some() && ray.is_some()) {
                    self.error("TraceRayInline needs an acceleration structure and a ray".into());
                }
                if let Some(g) = accel {
                    self.expect_resource(*g, "TraceRayInline", |r| {
                        matches!(r, ResourceType::AccelerationStructure)
                    });
                }
                if let Some(r) = ray {
                    self.place(r);
                }
                if let Some(l) = result {
                    self.local(*l);
                }
            }
            Stmt::Wave {
                op,
                value,
                extra,
                result,
            } => {
                let Some((operand, want_extra)) = op.info().wave else {
                    self.error(format!("`{}` is not a wave intrinsic", op.name()));
                    return;
                };
                let vt = value.and_then(|v| self.expr(v));
                match (operand == dxr_abi::WaveOperand::None, &vt) {
                    (true, None) => {}
                    (false, Some(Type::Scalar(_) | Type::Vector(..))) => {}
                    _ => self.error(format!(
                        "`{}` has a value operand of type {vt:?}",
                        op.name()
                    )),
                }
                let et = extra.and_then(|e| self.expr(e));
                let ok = match want_extra {
                    dxr_abi::WaveExtra::None => et.is_none(),
                    dxr_abi::WaveExtra::Lane => et == Some(Type::UINT),
                    dxr_abi::WaveExtra::Mask => et == Some(Type::Vector(ScalarKind::Uint, 4)),
                };
                if !ok {
                    self.error(format!(
                        "`{}` has a second operand of type {et:?}",
                        op.name()
                    ));
                }
                self.local(*result);
            }
            Stmt::CallShader {
                index,
                param,
                param_type,
            } => {
                self.expr(*index);
                self.place(param);
                self.struct_id(*param_type);
            }
            Stmt::HitObject(h) => {
                if let Some(p) = &h.hit {
                    self.place(p);
                }
                for a in &h.args {
                    if let Some(t) = self.expr(*a) {
                        let word = matches!(t, Type::RayQuery(_))
                            || (t.components() == Some(1)
                                && !t.scalar_kind().is_some_and(|k| k.is_64bit()));
                        if !word {
                            self.error(format!("a hit object argument of type {t:?}"));
                        }
                    }
                }
                if let Some(r) = &h.ray {
                    self.place(r);
                }
                if let Some((p, s)) = &h.data {
                    self.place(p);
                    self.struct_id(*s);
                }
                if let Some(l) = h.result {
                    self.local(l);
                }
            }
        }
    }
}

/// Whether a place of type `place` holds values of type `value`. A resource variable (a local,
/// or a field of a struct) holds the resource's binding slot, a `uint`.
fn same_value_type(place: &Type, value: &Type) -> bool {
    place == value || (matches!(place, Type::Resource(_)) && *value == Type::UINT)
}

fn is_texture(r: &ResourceType) -> bool {
    matches!(
        r,
        ResourceType::RwTexture2D(..) | ResourceType::Texture2D(..) | ResourceType::Texture(..)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn expr(kind: ExprKind, ty: Type) -> Expr {
        Expr {
            kind,
            ty,
            span: Span::default(),
        }
    }

    fn module(f: Function) -> Module {
        Module {
            functions: vec![f],
            ..Module::default()
        }
    }

    #[test]
    fn a_well_formed_function_passes() {
        let f = Function {
            name: "f".into(),
            ret: Type::UINT,
            locals: vec![Local {
                name: "x".into(),
                ty: Type::UINT,
            }],
            exprs: vec![
                expr(ExprKind::Literal(Literal::Uint(1)), Type::UINT),
                expr(
                    ExprKind::Load(Place::root(PlaceRoot::Local(LocalId(0)))),
                    Type::UINT,
                ),
            ],
            body: vec![
                (
                    Stmt::Store(Place::root(PlaceRoot::Local(LocalId(0))), ExprId(0)),
                    Span::default(),
                ),
                (Stmt::Return(Some(ExprId(1))), Span::default()),
            ],
            ..Function::default()
        };
        assert_eq!(verify(&module(f)), vec![]);
    }

    #[test]
    fn broken_invariants_are_reported() {
        let lit = expr(ExprKind::Literal(Literal::Uint(1)), Type::UINT);
        let f = Function {
            name: "f".into(),
            ret: Type::Void,
            locals: vec![Local {
                name: "x".into(),
                ty: Type::FLOAT,
            }],
            exprs: vec![
                lit.clone(),
                expr(
                    ExprKind::Binary(BinaryOp::Add, ExprId(0), ExprId(0)),
                    Type::UINT,
                ),
                expr(ExprKind::Literal(Literal::Float(1.0)), Type::UINT),
            ],
            body: vec![
                (Stmt::Break, Span::default()),
                (
                    Stmt::Store(Place::root(PlaceRoot::Local(LocalId(0))), ExprId(1)),
                    Span::default(),
                ),
                (Stmt::Return(Some(ExprId(2))), Span::default()),
                (Stmt::Call(FuncId(7), vec![], None), Span::default()),
            ],
            ..Function::default()
        };
        let got: Vec<String> = verify(&module(f))
            .into_iter()
            .map(|e| e.to_string())
            .collect();
        assert_eq!(
            got,
            [
                "in `f`: `break` or `continue` outside a loop",
                "in `f`: a store of a Scalar(Uint) into a Scalar(Float) place",
                "in `f`: a float literal typed Scalar(Uint)",
                "in `f`: a return of a Scalar(Uint) from a Void function",
                "in `f`: a call of function f7, which does not exist",
                "in `f`: expression e0 has 2 parents",
            ]
        );
    }
}
