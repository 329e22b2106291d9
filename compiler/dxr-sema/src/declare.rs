//! Declarations: structs, enums, methods, globals, functions and entry points.

use super::*;

/// The largest array, in bytes.
pub(crate) const MAX_ARRAY_BYTES: u64 = 1 << 28;

impl<'a> Sema<'a> {
    pub(super) fn declare_items(&mut self, items: &'a [ast::Item], bodies: &mut Vec<Body<'a>>) {
        for item in items {
            match item {
                ast::Item::Struct(st) => {
                    self.declare_struct(st);
                    self.declare_methods(st, bodies);
                }
                ast::Item::PackMatrix(row_major, _) => self.pack_row_major = *row_major,
                ast::Item::UsingNamespace(n, _) => {
                    let q = self.qualify(n.name.trim_start_matches("::"));
                    self.using_namespaces.push(q);
                }
                ast::Item::Interface(i) => {
                    if let Some(f) = i.fields.first() {
                        self.error(
                            Diagnostic::error(
                                "E0248",
                                f.span,
                                format!("interface `{}` declares a field", i.name.name),
                            )
                            .with_label("interfaces declare methods only"),
                        );
                    }
                    self.interfaces.insert(self.qualify(&i.name.name), i);
                }
                ast::Item::Typedef(td) => {
                    if let Some(t) = self.resolve_type(&td.ty) {
                        let n = self.qualify(&td.name.name);
                        self.types.insert(n, t);
                    }
                }
                ast::Item::CBuffer(cb) => self.declare_cbuffer(cb),
                ast::Item::Var(v) => self.declare_global(v),
                ast::Item::Function(f)
                    if has_resource_params(f)
                        && !f
                            .attrs
                            .iter()
                            .any(|a| matches!(a.name.name.as_str(), "shader" | "numthreads")) =>
                {
                    // Instantiated per resource argument at its calls (resources are bindings,
                    // not values).
                    if f.body.is_some() {
                        self.resource_fns
                            .entry(self.qualify(&f.name.name))
                            .or_default()
                            .push(FnTemplate {
                                params: Vec::new(),
                                consts: Vec::new(),
                                decl: f,
                                ns: self.cur_ns.clone(),
                            });
                    }
                }
                ast::Item::Function(f) => {
                    if let Some(id) = self.declare_function(f, None) {
                        bodies.push(Body {
                            id,
                            decl: f,
                            ns: self.cur_ns.clone(),
                            this: None,
                            bindings: Vec::new(),
                            aliases: Vec::new(),
                            depth: 0,
                        });
                    }
                }
                ast::Item::Namespace(name, inner, _) => {
                    let saved = self.cur_ns.clone();
                    self.cur_ns = self.qualify(&name.name);
                    self.declare_items(inner, bodies);
                    self.cur_ns = saved;
                }
                ast::Item::Enum(e) => self.declare_enum(e),
                ast::Item::Template(params, inner, _)
                    if matches!(&**inner, ast::Item::Function(_)) =>
                {
                    let ast::Item::Function(f) = &**inner else {
                        continue;
                    };
                    // Instantiated at its calls (its body is checked per instance).
                    self.fn_templates
                        .entry(self.qualify(&f.name.name))
                        .or_default()
                        .push(FnTemplate {
                            params: params.iter().map(|p| p.name.name.clone()).collect(),
                            consts: params.iter().map(|p| p.constant.is_some()).collect(),
                            decl: f,
                            ns: self.cur_ns.clone(),
                        });
                }
                ast::Item::Template(params, inner, _)
                    if matches!(&**inner, ast::Item::Struct(_)) =>
                {
                    let ast::Item::Struct(st) = &**inner else {
                        continue;
                    };
                    self.struct_templates.insert(
                        self.qualify(&st.name.name),
                        StructTemplate {
                            params: params.iter().map(|p| p.name.name.clone()).collect(),
                            consts: params.iter().map(|p| p.constant.is_some()).collect(),
                            decl: st,
                            ns: self.cur_ns.clone(),
                        },
                    );
                }
                ast::Item::Template(params, inner, span) => {
                    let what = match &**inner {
                        ast::Item::Struct(s) => Some(("struct", &s.name)),
                        _ => None,
                    };
                    let names: Vec<&str> = params.iter().map(|p| p.name.name.as_str()).collect();
                    let mut d = Diagnostic::error(
                        "E0211",
                        *span,
                        match what {
                            Some((kind, name)) => {
                                format!("{kind} templates are not supported yet: `{}`", name.name)
                            }
                            None => "templates are not supported yet".to_string(),
                        },
                    )
                    .with_label(format!("template <{}>", names.join(", ")));
                    d = d.with_note(
                        "write the struct once per type it is used with (function templates are supported); its uses are not reported again",
                    );
                    self.error(d);
                    if let Some((_, name)) = what {
                        self.template_names.insert(self.qualify(&name.name));
                    }
                }
                ast::Item::Unsupported(what, span) => {
                    self.error(
                        Diagnostic::error("E0211", *span, format!("{what} are not supported yet"))
                            .with_label("outside the supported subset"),
                    );
                }
                ast::Item::Error(_) => {}
            }
        }
    }

    pub(super) fn declare_enum(&mut self, e: &ast::EnumDecl) {
        // Enums are ints; `E::A` always names a value, plain enums also bring `A` into scope.
        let en = self.qualify(&e.name.name);
        self.types.insert(en.clone(), ir::Type::INT);
        let mut next: i64 = 0;
        for (name, value) in &e.variants {
            if let Some(v) = value {
                match self.const_i64(v) {
                    Some(x) => next = x,
                    None => continue,
                }
            }
            let val = GlobalName::Enum(next as i32);
            self.globals
                .insert(format!("{en}::{}", name.name), val.clone());
            if !e.scoped {
                let q = self.qualify(&name.name);
                self.globals.insert(q, val);
            }
            next += 1;
        }
    }

    pub(super) fn declare_methods(&mut self, st: &'a ast::StructDecl, bodies: &mut Vec<Body<'a>>) {
        let Some(ir::Type::Struct(sid)) = self.lookup_type(&st.name.name) else {
            return;
        };
        let ns = self.qualify(&st.name.name);
        self.declare_methods_of(st, sid, ns, bodies);
    }

    /// The methods named `name` that `sid` inherits: from its nearest base that has any, with
    /// that base.
    pub(crate) fn base_methods(
        &self,
        sid: ir::StructId,
        name: &str,
    ) -> Option<(ir::StructId, Vec<ir::FuncId>)> {
        let mut cur = sid;
        while let Some(&b) = self.base_of.get(&cur) {
            let c: Vec<ir::FuncId> = self
                .methods
                .get(&b)
                .map(|ms| {
                    ms.iter()
                        .filter(|(n, _)| n == name)
                        .map(|(_, f)| *f)
                        .collect()
                })
                .unwrap_or_default();
            if !c.is_empty() {
                return Some((b, c));
            }
            cur = b;
        }
        None
    }

    /// The base struct of `st`, if it names one (bases that are interfaces are not).
    pub(super) fn base_struct(&self, st: &ast::StructDecl) -> Option<ir::StructId> {
        st.bases
            .iter()
            .find_map(|b| match self.lookup_type(&b.name) {
                Some(ir::Type::Struct(id)) => Some(id),
                _ => None,
            })
    }

    /// Declares a struct's own methods (inherited ones stay the base's: a call finds them
    /// through [`Sema::base_methods`] and passes the object viewed as its base, so calls inside
    /// them bind to the base's methods as in C++ and DXC). Then checks that the struct, with
    /// what it inherits, defines every method its interfaces declare.
    pub(super) fn declare_methods_of(
        &mut self,
        st: &'a ast::StructDecl,
        sid: ir::StructId,
        ns: String,
        bodies: &mut Vec<Body<'a>>,
    ) {
        let own = |m: &ast::FunctionDecl| {
            st.methods
                .iter()
                .any(|o| o.name.name == m.name.name && o.params.len() == m.params.len())
        };
        let mut all: Vec<&'a ast::FunctionDecl> = self
            .base_struct(st)
            .and_then(|b| self.struct_methods.get(&b))
            .map(|v| v.iter().copied().filter(|m| !own(m)).collect())
            .unwrap_or_default();
        all.extend(st.methods.iter());
        self.struct_methods.insert(sid, all.clone());
        for b in &st.bases {
            let iface = self
                .scoped_names(&b.name)
                .into_iter()
                .find_map(|n| self.interfaces.get(&n).copied());
            match (iface, self.lookup_type(&b.name)) {
                (Some(i), _) => {
                    for m in &i.methods {
                        let found = all.iter().any(|o| {
                            o.name.name == m.name.name && o.params.len() == m.params.len()
                        });
                        if !found {
                            self.error(
                                Diagnostic::error(
                                    "E0248",
                                    st.name.span,
                                    format!(
                                        "`{}` does not define `{}` of interface `{}` ({} parameter{})",
                                        st.name.name,
                                        m.name.name,
                                        i.name.name,
                                        m.params.len(),
                                        if m.params.len() == 1 { "" } else { "s" }
                                    ),
                                )
                                .with_label("missing method")
                                .with_secondary(m.name.span, "declared here"),
                            );
                        }
                    }
                }
                (None, Some(ir::Type::Struct(_))) => {}
                (None, _) => {
                    self.error(
                        Diagnostic::error(
                            "E0201",
                            b.span,
                            format!("unknown base `{}`: not a struct or interface", b.name),
                        )
                        .with_label("base here"),
                    );
                }
            }
        }
        let saved = std::mem::replace(&mut self.cur_ns, ns);
        for (params, m) in &st.method_templates {
            // Instantiated at its calls, like a function template, with `this`.
            let t = FnTemplate {
                params: params.iter().map(|p| p.name.name.clone()).collect(),
                consts: params.iter().map(|p| p.constant.is_some()).collect(),
                decl: m,
                ns: self.cur_ns.clone(),
            };
            self.method_templates
                .entry(sid)
                .or_default()
                .push((m.name.name.clone(), t));
        }
        for m in &st.methods {
            // A `static` member function has no `this`: a function named `S::f`.
            if m.modifiers.iter().any(|(x, _)| *x == ast::Modifier::Static) {
                if let Some(id) = self.declare_function(m, None) {
                    bodies.push(Body {
                        id,
                        decl: m,
                        ns: self.cur_ns.clone(),
                        this: None,
                        bindings: Vec::new(),
                        aliases: Vec::new(),
                        depth: 0,
                    });
                }
                continue;
            }
            if has_resource_params(m) && m.body.is_some() {
                // Instantiated per resource argument at its calls, with `this`.
                self.resource_methods
                    .entry((sid, m.name.name.clone()))
                    .or_default()
                    .push(FnTemplate {
                        params: Vec::new(),
                        consts: Vec::new(),
                        decl: m,
                        ns: self.cur_ns.clone(),
                    });
                continue;
            }
            if let Some(id) = self.declare_function(m, Some(sid)) {
                self.methods
                    .entry(sid)
                    .or_default()
                    .push((m.name.name.clone(), id));
                bodies.push(Body {
                    id,
                    decl: m,
                    ns: self.cur_ns.clone(),
                    this: Some(sid),
                    bindings: Vec::new(),
                    aliases: Vec::new(),
                    depth: 0,
                });
            }
        }
        self.cur_ns = saved;
    }

    pub(super) fn declare_struct(&mut self, st: &ast::StructDecl) {
        let qname = self.qualify(&st.name.name);
        self.declare_struct_named(st, qname, st.name.name.clone());
    }

    pub(super) fn declare_struct_named(
        &mut self,
        st: &ast::StructDecl,
        qname: String,
        display: String,
    ) -> Option<ir::StructId> {
        // Nested definitions first, as `Outer::Inner`; the fields resolve inside `Outer`, so
        // they may name them unqualified.
        let inner_ns = match qname.rsplit_once("::") {
            Some((ns, _)) => format!("{ns}::{}", st.name.name),
            None => st.name.name.clone(),
        };
        let saved_ns = std::mem::replace(&mut self.cur_ns, inner_ns);
        for n in &st.nested {
            let q = self.qualify(&n.name.name);
            self.declare_struct_named(n, q, n.name.name.clone());
        }
        let id = self.declare_struct_fields(st, qname, display);
        self.cur_ns = saved_ns;
        id
    }

    pub(super) fn declare_struct_fields(
        &mut self,
        st: &ast::StructDecl,
        qname: String,
        display: String,
    ) -> Option<ir::StructId> {
        let mut spans = Vec::new();
        let mut fields = Vec::new();
        // A derived struct starts with its base's fields (C++ layout, as DXC).
        let base = self.base_struct(st);
        let mut row_major = Vec::new();
        let mut bits: Vec<(String, BitField)> = Vec::new();
        // The storage unit bitfields are filling: (field index, bits used, its kind).
        let mut unit: Option<(u32, u32, ir::ScalarKind)> = None;
        if let Some(b) = base {
            bits = self
                .bitfields
                .iter()
                .filter(|((s, _), _)| *s == b.0)
                .map(|((_, n), f)| (n.clone(), *f))
                .collect();
            fields = self.module.struct_def(b).fields.clone();
            spans = self.field_spans.get(&b.0).cloned().unwrap_or_default();
            row_major = (0..fields.len() as u32)
                .map(|i| self.module.row_major_fields.contains(&(b.0, i)))
                .collect();
        }
        for f in &st.fields {
            let Some(ty) = self.resolve_type(&f.ty) else {
                continue;
            };
            // A resource field holds which binding it refers to (HLSL 2021 resources in
            // structs): such structs live in private memory only.
            if matches!(
                ty,
                ir::Type::Resource(ir::ResourceType::AccelerationStructure)
            ) {
                self.error(
                    Diagnostic::error(
                        "E0202",
                        f.ty.span,
                        "acceleration structures cannot be struct fields",
                    )
                    .with_label("resource type here"),
                );
                continue;
            }
            let rm = self.row_major(&f.modifiers);
            for d in &f.declarators {
                if let Some((width, span)) = d.bitfield {
                    // C's packing: consecutive bitfields of one type share a 32-bit unit, from
                    // its low bits; a field that does not fit, or `: 0`, starts the next.
                    let kind = match ty {
                        ir::Type::Scalar(k @ (ir::ScalarKind::Uint | ir::ScalarKind::Int)) => k,
                        _ => {
                            self.error(
                                Diagnostic::error(
                                    "E0210",
                                    d.span,
                                    format!(
                                        "bitfield `{}` must be a 32-bit `uint` or `int`",
                                        d.name.name
                                    ),
                                )
                                .with_label("not a 32-bit integer"),
                            );
                            continue;
                        }
                    };
                    if width > 32 || (width == 0 && !d.name.name.is_empty()) {
                        self.error(
                            Diagnostic::error(
                                "E0210",
                                span,
                                format!(
                                    "bitfield `{}` has {width} bits; a 32-bit field takes 1 to 32",
                                    d.name.name
                                ),
                            )
                            .with_label("bitfield width"),
                        );
                        continue;
                    }
                    let width = width as u32;
                    let (storage, shift) = match unit {
                        Some((i, used, k)) if k == kind && used + width <= 32 => (i, used),
                        _ => {
                            let i = fields.len() as u32;
                            fields.push((format!("$bits{i}"), ty.clone()));
                            spans.push(d.name.span);
                            row_major.push(false);
                            (i, 0)
                        }
                    };
                    unit = Some((storage, shift + width, kind));
                    bits.push((
                        d.name.name.clone(),
                        BitField {
                            storage,
                            shift,
                            width,
                            signed: kind == ir::ScalarKind::Int,
                        },
                    ));
                    continue;
                }
                unit = None;
                self.check_access_qualifiers(d, true);
                let Some(ty) = self.array_type(ty.clone(), d) else {
                    continue;
                };
                fields.push((d.name.name.clone(), ty));
                spans.push(d.name.span);
                row_major.push(rm);
            }
        }
        if self.types.contains_key(&qname) {
            self.error(
                Diagnostic::error(
                    "E0203",
                    st.name.span,
                    format!("`{}` is defined more than once", st.name.name),
                )
                .with_label("redefined here"),
            );
            return None;
        }
        let id = ir::StructId(self.module.structs.len() as u32);
        self.module.structs.push(ir::StructDef {
            name: display,
            fields,
        });
        self.field_spans.insert(id.0, spans);
        for (n, b) in bits {
            self.bitfields.insert((id.0, n), b);
        }
        for (i, rm) in row_major.into_iter().enumerate() {
            if rm {
                self.module.row_major_fields.insert((id.0, i as u32));
            }
        }
        self.types.insert(qname, ir::Type::Struct(id));
        if let Some(b) = base {
            self.base_of.insert(id, b);
        }
        Some(id)
    }

    /// Applies a declarator's array dimensions to `ty`.
    pub(super) fn array_type(&mut self, ty: ir::Type, d: &ast::Declarator) -> Option<ir::Type> {
        let mut ty = ty;
        for dim in d.array.iter().rev() {
            let n = match dim {
                Some(e) => self.const_u32(e)?,
                None => {
                    self.error(
                        Diagnostic::error("E0204", d.name.span, "array size is required here")
                            .with_label("unsized array"),
                    );
                    return None;
                }
            };
            if n == 0 {
                self.error(
                    Diagnostic::error("E0204", d.name.span, "array size must be at least 1")
                        .with_label("zero-sized array"),
                );
                return None;
            }
            ty = self.sized_array(ty, n, d.name.span)?;
        }
        Some(ty)
    }

    /// `elem[n]`, or E0204 when it would be larger than [`MAX_ARRAY_BYTES`] (sizes are 32-bit
    /// byte counts, and nothing that large fits a shader's memory).
    pub(super) fn sized_array(
        &mut self,
        elem: ir::Type,
        n: u32,
        span: dxr_diag::Span,
    ) -> Option<ir::Type> {
        let bytes = self.module.size_of(&elem) as u64 * n as u64;
        if bytes > MAX_ARRAY_BYTES {
            self.error(
                Diagnostic::error(
                    "E0204",
                    span,
                    format!(
                        "an array of {n} elements of {} bytes is too large ({bytes} bytes; the limit is 2^28)",
                        self.module.size_of(&elem)
                    ),
                )
                .with_label("too large"),
            );
            return None;
        }
        Some(ir::Type::Array(Box::new(elem), n))
    }

    pub(super) fn define_global(&mut self, ident: &ast::Ident, g: GlobalName) {
        let name = self.qualify(&ident.name);
        if self.globals.contains_key(&name)
            && !matches!(self.globals.get(&name), Some(GlobalName::Builtin(_)))
        {
            self.error(
                Diagnostic::error(
                    "E0203",
                    ident.span,
                    format!("`{}` is defined more than once", ident.name),
                )
                .with_label("redefined here"),
            );
            return;
        }
        self.globals.insert(name, g);
    }

    pub(super) fn declare_global(&mut self, v: &'a ast::VarDecl) {
        if v.ty.name.name == "ConstantBuffer" {
            return self.declare_constant_buffer(v);
        }
        if dxr_abi::SUBOBJECT_TYPES.contains(&v.ty.name.name.as_str()) {
            return self.declare_subobject(v);
        }
        let Some(ty) = self.resolve_type(&v.ty) else {
            // Still define the names, so that uses do not report a second error.
            for d in &v.declarators {
                self.globals.insert(
                    self.qualify(&d.name.name),
                    GlobalName::Global(ir::GlobalId(u32::MAX), ir::Type::Void),
                );
            }
            return;
        };
        if v.modifiers
            .iter()
            .any(|(m, _)| *m == ast::Modifier::GroupShared)
        {
            self.groupshared_global(v, &ty);
            return;
        }
        let is_static = v.modifiers.iter().any(|(m, _)| *m == ast::Modifier::Static);
        let is_const = v.modifiers.iter().any(|(m, _)| *m == ast::Modifier::Const);
        for d in &v.declarators {
            self.no_bitfield(d);
            self.check_access_qualifiers(d, false);
            // `Texture2D t[4]`: four bindings `t[0]` … `t[3]`, indexed with constants.
            // `Texture2D t[]`: as many bindings as the run declares (`LowerOptions`).
            let unbounded = matches!(d.array.as_slice(), [None]);
            let fixed = match d.array.as_slice() {
                [Some(n)] if matches!(ty, ir::Type::Resource(_)) => match self.const_u32(n) {
                    // One binding slot per element, as for unbounded arrays.
                    Some(n) if (1..=MAX_RESOURCE_ARRAY).contains(&n) => Some(n),
                    size => {
                        let what = match size {
                            Some(n) => {
                                format!("has {n} elements; 1 to {MAX_RESOURCE_ARRAY} are supported")
                            }
                            None => "needs a constant size".to_string(),
                        };
                        self.error(
                            Diagnostic::error(
                                "E0211",
                                d.span,
                                format!("resource array `{}` {what}", d.name.name),
                            )
                            .with_label("array of resources"),
                        );
                        self.globals.insert(
                            self.qualify(&d.name.name),
                            GlobalName::Global(ir::GlobalId(u32::MAX), ir::Type::Void),
                        );
                        continue;
                    }
                },
                [Some(n)] => self.const_u32(n).filter(|n| (1..=4096).contains(n)),
                [None] if matches!(ty, ir::Type::Resource(_)) => {
                    let n = self
                        .array_sizes
                        .get(&self.qualify(&d.name.name))
                        .or_else(|| self.array_sizes.get(&d.name.name))
                        .copied()
                        .unwrap_or(0);
                    if n > MAX_RESOURCE_ARRAY {
                        self.error(
                            Diagnostic::error(
                                "E0211",
                                d.span,
                                format!(
                                    "`{}` is given {n} descriptors; at most {MAX_RESOURCE_ARRAY} are supported",
                                    d.name.name
                                ),
                            )
                            .with_label("unbounded resource array"),
                        );
                        continue;
                    }
                    Some(n)
                }
                _ => None,
            };
            if let (ir::Type::Resource(rt), Some(n)) = (&ty, fixed) {
                let mut ids = Vec::new();
                for i in 0..n {
                    let slot = self.alloc_slot();
                    if i == 0 {
                        self.record_register(slot, &d.register);
                    } else if let Some(r) = self
                        .module
                        .registers
                        .iter()
                        .find(|(s, _)| *s == slot - i)
                        .map(|(_, r)| *r)
                    {
                        // Elements take consecutive registers.
                        self.module.registers.push((
                            slot,
                            dxr_abi::Register {
                                index: r.index + i,
                                ..r
                            },
                        ));
                    }
                    let g = ir::GlobalId(self.module.globals.len() as u32);
                    self.module.globals.push(ir::Global {
                        name: format!("{}[{i}]", d.name.name),
                        kind: ir::GlobalKind::Resource {
                            slot,
                            ty: rt.clone(),
                        },
                    });
                    ids.push(g);
                }
                self.define_global(
                    &d.name,
                    GlobalName::ResourceArray(ids, ty.clone(), unbounded),
                );
                continue;
            }
            if let (ir::Type::Resource(_), false) = (&ty, d.array.is_empty()) {
                self.error(
                    Diagnostic::error(
                        "E0211",
                        d.span,
                        format!("multi-dimensional resource arrays are not supported yet: `{}`", d.name.name),
                    )
                    .with_label("array of resources")
                    .with_note("use one dimension (one binding per element); uses of this array are not reported again"),
                );
                self.globals.insert(
                    self.qualify(&d.name.name),
                    GlobalName::Global(ir::GlobalId(u32::MAX), ir::Type::Void),
                );
                continue;
            }
            if let ir::Type::Resource(rt) = &ty {
                let rt = rt.clone();
                let slot = self.alloc_slot();
                self.record_register(slot, &d.register);
                let g = ir::GlobalId(self.module.globals.len() as u32);
                self.module.globals.push(ir::Global {
                    name: d.name.name.clone(),
                    kind: ir::GlobalKind::Resource { slot, ty: rt },
                });
                self.define_global(&d.name, GlobalName::Global(g, ty.clone()));
                continue;
            }
            if is_static {
                // Aggregates and initializer lists live in static memory even when `const`
                // (then read-only): only scalar and vector constants are expanded at their uses.
                let in_memory = !is_const
                    || !d.array.is_empty()
                    || !ty.is_value()
                    || matches!(
                        d.init.as_ref().map(|i| &i.kind),
                        Some(ast::ExprKind::InitList(_))
                    );
                if in_memory {
                    // [policy] Each invocation has its own copy, initialised when its entry
                    // point starts.
                    let sized = if matches!(d.array.first(), Some(None)) {
                        self.unsized_static(&ty, d)
                    } else {
                        self.array_type(ty.clone(), d)
                    };
                    let Some(ty) = sized else {
                        continue;
                    };
                    if is_const && d.init.is_none() {
                        self.missing_const_init(d);
                    }
                    let offset = self
                        .module
                        .statics_size
                        .next_multiple_of(self.module.align_of(&ty));
                    self.module.statics_size = offset + self.module.size_of(&ty).max(4);
                    let g = ir::GlobalId(self.module.globals.len() as u32);
                    self.module.globals.push(ir::Global {
                        name: self.qualify(&d.name.name),
                        kind: ir::GlobalKind::Static {
                            offset,
                            ty: ty.clone(),
                        },
                    });
                    self.define_global(&d.name, GlobalName::Global(g, ty.clone()));
                    if is_const {
                        self.const_statics.insert(g);
                    }
                    self.static_inits
                        .push((g, ty, d.init.as_ref(), d.span, self.cur_ns.clone()));
                    continue;
                }
                let Some(init) = &d.init else {
                    self.missing_const_init(d);
                    continue;
                };
                if !ty.is_value() {
                    self.error(
                        Diagnostic::error(
                            "E0205",
                            v.ty.span,
                            "only scalar and vector `static const` values are supported yet",
                        )
                        .with_label("unsupported constant type"),
                    );
                    continue;
                }
                let idx = self.consts.len();
                self.consts.push(ConstDecl {
                    ty: ty.clone(),
                    init,
                    span: d.name.span,
                    ns: self.cur_ns.clone(),
                });
                self.define_global(&d.name, GlobalName::Const(idx));
                continue;
            }
            // A plain global is a uniform in the implicit `$Globals` constant buffer.
            let row_major = self.row_major(&v.modifiers);
            let Some(ty) = self.array_type(ty.clone(), d) else {
                continue;
            };
            let pack = d.packoffset.as_ref().and_then(|p| self.packoffset(p));
            self.implicit_globals.push(CBufferMember {
                name: d.name.clone(),
                ty,
                span: v.ty.span,
                row_major,
                pack,
            });
        }
    }

    pub(super) fn declare_implicit_globals(&mut self) {
        let members = std::mem::take(&mut self.implicit_globals);
        if !members.is_empty() {
            self.add_cbuffer("$Globals".to_string(), members);
        }
    }

    pub(super) fn declare_function(
        &mut self,
        f: &'a ast::FunctionDecl,
        this: Option<ir::StructId>,
    ) -> Option<ir::FuncId> {
        if f.name.name.starts_with("operator")
            && !f.name.name[8..].starts_with(|c: char| c.is_alphanumeric() || c == '_')
        {
            // HLSL 2021 overloads member operators only, and not `&&`, `||`, `=` or `()`.
            let why = match &f.name.name[8..] {
                "&&" | "||" => Some("HLSL does not allow overloading `&&` and `||`"),
                "=" => Some("HLSL does not allow overloading assignment"),
                "()" => Some("`operator()` is not supported yet"),
                _ if this.is_none() => Some("HLSL 2021 overloads operators as struct members only"),
                _ => None,
            };
            if let Some(why) = why {
                self.error(
                    Diagnostic::error(
                        "E0211",
                        f.name.span,
                        format!("`{}` cannot be declared: {why}", f.name.name),
                    )
                    .with_label("user-defined operator"),
                );
                return None;
            }
        }
        let ret = self.resolve_type(&f.ret);
        let mut params = Vec::new();
        let mut defaults = Vec::new();
        if let Some(sid) = this {
            // Methods take the object as a hidden first parameter.
            params.push(ir::Param {
                name: "this".into(),
                ty: ir::Type::Struct(sid),
                kind: ir::ParamKind::InOut,
            });
            defaults.push(None);
        }
        let mut ok = ret.is_some();
        for p in &f.params {
            let Some(mut ty) = self.resolve_type(&p.ty) else {
                ok = false;
                continue;
            };
            for dim in p.array.iter().rev() {
                let Some(n) = dim.as_ref().and_then(|e| self.const_u32(e)) else {
                    self.error(
                        Diagnostic::error(
                            "E0204",
                            p.name.span,
                            "array parameters need a constant size",
                        )
                        .with_label("unsized array"),
                    );
                    ok = false;
                    break;
                };
                match self.sized_array(ty.clone(), n, p.name.span) {
                    Some(t) => ty = t,
                    None => {
                        ok = false;
                        break;
                    }
                }
            }
            let kind = match p.dir {
                ast::ParamDir::In => ir::ParamKind::In,
                ast::ParamDir::Out => ir::ParamKind::Out,
                ast::ParamDir::InOut => ir::ParamKind::InOut,
            };
            if matches!(ty, ir::Type::Resource(_)) {
                if self.resource_params.iter().any(|(n, _)| *n == p.name.name) {
                    // Bound to its argument's resource in this instance.
                    continue;
                }
                if self.resource_value_params.contains(&p.name.name) {
                    // Passed as the binding it names (a resource held in memory by the caller).
                    params.push(ir::Param {
                        name: p.name.name.clone(),
                        ty,
                        kind: ir::ParamKind::In,
                    });
                    defaults.push(None);
                    continue;
                }
                self.error(
                    Diagnostic::error(
                        "E0202",
                        p.ty.span,
                        "resources can be parameters of functions and methods only, not of entry points or static methods",
                    )
                    .with_label("resource parameter"),
                );
                ok = false;
                // Still a name in the body, of no type: its uses are not reported again.
                params.push(ir::Param {
                    name: p.name.name.clone(),
                    ty: ir::Type::Void,
                    kind,
                });
                defaults.push(p.default.as_ref());
                continue;
            }
            params.push(ir::Param {
                name: p.name.name.clone(),
                ty,
                kind,
            });
            defaults.push(p.default.as_ref());
        }
        let ret = ret.unwrap_or(ir::Type::Void);
        let qname = self.qualify(&f.name.name);
        // A prototype (`float f(float x);`) declares the function; the definition with the
        // same parameter types, before or after it, gives the body (one function either way).
        let same = |s: &Self| {
            s.functions.get(&qname).and_then(|ids| {
                ids.iter().copied().find(|id| {
                    let sig = &s.signatures[id.0 as usize];
                    sig.params.len() == params.len()
                        && sig.params.iter().zip(&params).all(|(a, b)| a.ty == b.ty)
                })
            })
        };
        if let Some(id) = same(self) {
            // A second prototype, or a prototype after the definition, adds nothing.
            f.body.as_ref()?;
            if self.prototypes.remove(&id) {
                // The body sees the definition's parameter names, not the prototype's.
                self.module.functions[id.0 as usize].params = params.clone();
                self.signatures[id.0 as usize].params = params;
                self.signatures[id.0 as usize].defaults = defaults;
                self.signatures[id.0 as usize].span = f.name.span;
                self.module.functions[id.0 as usize].span = f.span;
                if this.is_none() {
                    self.declare_entry(id, f, ok);
                }
                return Some(id);
            }
        }
        let id = ir::FuncId(self.module.functions.len() as u32);
        if f.body.is_none() {
            self.prototypes.insert(id);
        }
        self.module.functions.push(ir::Function {
            name: qname.clone(),
            params: params.clone(),
            ret: ret.clone(),
            locals: Vec::new(),
            exprs: Vec::new(),
            body: Vec::new(),
            span: f.span,
        });
        self.facts.push(FunctionFacts::default());
        self.signatures.push(Signature {
            params,
            ret,
            span: f.name.span,
            defaults,
        });
        self.functions.entry(qname).or_default().push(id);
        // A prototype has no body to lower.
        f.body.as_ref()?;
        if this.is_none() {
            self.declare_entry(id, f, ok);
        }
        Some(id)
    }

    pub(super) fn declare_entry(&mut self, id: ir::FuncId, f: &ast::FunctionDecl, sig_ok: bool) {
        let numthreads = f.attrs.iter().find(|a| a.name.name == "numthreads");
        let Some(attr) = f.attrs.iter().find(|a| a.name.name == "shader") else {
            // A compute shader compiled on its own (`-T cs_6_x`) has no `[shader]` attribute;
            // in a library (`-T lib_6_x`) such a function is a helper, as DXC takes it.
            if let Some(nt) = numthreads {
                if self.library {
                    self.diags.push(
                        Diagnostic::warning(
                            "W0011",
                            nt.span,
                            format!(
                                "`{}` has `[numthreads]` but no `[shader(\"compute\")]`: in a library it is not an entry point",
                                f.name.name
                            ),
                        )
                        .with_label("not an entry point with -T lib_6_x")
                        .with_note("add `[shader(\"compute\")]` to export it, or compile the file with -T cs_6_x"),
                    );
                } else {
                    self.declare_compute_entry(id, f, nt, sig_ok);
                }
            }
            return;
        };
        let stage_name = match attr.args.as_slice() {
            [ast::Expr {
                kind: ast::ExprKind::Str(s),
                ..
            }] => s.clone(),
            _ => {
                self.error(
                    Diagnostic::error(
                        "E0300",
                        attr.span,
                        "`shader` takes one string: the stage name",
                    )
                    .with_label("expected [shader(\"raygeneration\")] or similar"),
                );
                return;
            }
        };
        let Some(stage) = dxr_abi::Stage::from_attribute_name(&stage_name) else {
            let names: Vec<&str> = dxr_abi::Stage::ALL
                .iter()
                .map(|s| s.attribute_name())
                .collect();
            let hint = suggest(&stage_name, names.iter().copied());
            self.error(
                Diagnostic::error(
                    "E0300",
                    attr.args[0].span,
                    format!("unknown shader stage \"{stage_name}\""),
                )
                .with_label("not a ray-tracing stage")
                .with_note(format!("the stages are: {}", names.join(", ")))
                .with_suggestion(hint),
            );
            return;
        };
        if stage == dxr_abi::Stage::Compute {
            match numthreads {
                Some(nt) => self.declare_compute_entry(id, f, nt, sig_ok),
                None => self.error(
                    Diagnostic::error(
                        "E0308",
                        f.name.span,
                        "a compute shader needs `[numthreads(x, y, z)]`",
                    )
                    .with_label("no thread-group size"),
                ),
            }
            return;
        }
        if let Some(nt) = numthreads {
            self.error(
                Diagnostic::error(
                    "E0308",
                    nt.span,
                    format!("`numthreads` applies to compute shaders, not to a {stage} shader"),
                )
                .with_label("remove this attribute"),
            );
        }
        if let Some(ws) = f.attrs.iter().find(|a| a.name.name == "WaveSize") {
            self.error(
                Diagnostic::error(
                    "E0308",
                    ws.span,
                    format!("`WaveSize` applies to compute shaders, not to a {stage} shader"),
                )
                .with_label("remove this attribute")
                .with_note("the wave size of a ray-tracing dispatch is `--wave-size`"),
            );
        }
        if sig_ok {
            check::check_entry_signature(self, id, f, stage);
        }
        self.module.entries.push(ir::EntryPoint {
            name: f.name.name.clone(),
            stage,
            func: id,
            numthreads: [1, 1, 1],
            wave_size: None,
            compute_inputs: Vec::new(),
        });
    }

    /// A `[numthreads(x, y, z)]` entry: the group size within D3D12's limits, and parameters
    /// that each carry a compute system value.
    pub(super) fn declare_compute_entry(
        &mut self,
        id: ir::FuncId,
        f: &ast::FunctionDecl,
        nt: &ast::Attribute,
        sig_ok: bool,
    ) {
        let mut size = [1u32; 3];
        let mut ok = nt.args.len() == 3;
        if ok {
            for (i, a) in nt.args.iter().enumerate() {
                match self.const_u32(a) {
                    Some(v) => size[i] = v,
                    None => ok = false,
                }
            }
        } else {
            self.error(
                Diagnostic::error(
                    "E0308",
                    nt.span,
                    "`numthreads` takes three constant integers",
                )
                .with_label("expected [numthreads(x, y, z)]"),
            );
        }
        let max = dxr_abi::MAX_NUMTHREADS;
        let total = size.iter().map(|v| *v as u64).product::<u64>();
        if ok
            && (size.contains(&0)
                || (0..3).any(|i| size[i] > max[i])
                || total > dxr_abi::MAX_GROUP_THREADS as u64)
        {
            ok = false;
            self.error(
                Diagnostic::error(
                    "E0308",
                    nt.span,
                    format!(
                        "numthreads({}, {}, {}) is outside D3D12's limits",
                        size[0], size[1], size[2]
                    ),
                )
                .with_label("invalid thread-group size")
                .with_note(format!(
                    "each size is at least 1, x and y at most {}, z at most {}, and x·y·z at most {}",
                    max[0],
                    max[2],
                    dxr_abi::MAX_GROUP_THREADS
                )),
            );
        }
        let wave_size = f
            .attrs
            .iter()
            .find(|a| a.name.name == "WaveSize")
            .and_then(|a| self.wave_size_attr(a));
        let inputs = if sig_ok {
            check::check_compute_signature(self, id, f)
        } else {
            None
        };
        if let (true, Some(compute_inputs)) = (ok, inputs) {
            self.module.entries.push(ir::EntryPoint {
                name: f.name.name.clone(),
                stage: dxr_abi::Stage::Compute,
                func: id,
                numthreads: size,
                wave_size,
                compute_inputs,
            });
        }
    }

    /// `[WaveSize(N)]` (SM 6.6) or `[WaveSize(min, max[, preferred])]` (SM 6.8): wave sizes
    /// are powers of two from 4 to 128.
    fn wave_size_attr(&mut self, a: &ast::Attribute) -> Option<(u32, u32)> {
        let vals: Vec<Option<u32>> = a.args.iter().map(|e| self.const_u32(e)).collect();
        let valid =
            |v: &Option<u32>| v.is_some_and(|v| v.is_power_of_two() && (4..=128).contains(&v));
        let range = match vals.as_slice() {
            [n] if valid(n) => n.map(|n| (n, n)),
            [lo, hi] | [lo, hi, _] if vals.iter().all(valid) && lo <= hi => lo.zip(*hi),
            _ => None,
        };
        if range.is_none() {
            self.error(
                Diagnostic::error("E0308", a.span, "invalid `WaveSize`")
                    .with_label("expected `WaveSize(N)` or `WaveSize(min, max[, preferred])`")
                    .with_note("wave sizes are powers of two from 4 to 128, and min ≤ max"),
            );
        }
        range
    }

    pub(super) fn missing_const_init(&mut self, d: &ast::Declarator) {
        self.error(
            Diagnostic::error(
                "E0208",
                d.name.span,
                format!("`static const {}` needs an initializer", d.name.name),
            )
            .with_label("no value given"),
        );
    }

    /// Payload access qualifiers (`: read(caller) : write(closesthit, miss)`): on struct fields
    /// only, one `read` and one `write` list each, of the stages anyhit, closesthit, miss and
    /// caller ([policy] fact sheet §3: then every payload is copied whole).
    pub(crate) fn check_access_qualifiers(&mut self, d: &ast::Declarator, field: bool) {
        if d.access.is_empty() {
            return;
        }
        let bad = |s: &mut Self, span: Span, msg: String| {
            s.error(
                Diagnostic::error("E0249", span, msg)
                    .with_label("payload access qualifier")
                    .with_note("`field : read(stages) : write(stages)`, stages from anyhit, closesthit, miss and caller"),
            );
        };
        if !field {
            let (q, _) = &d.access[0];
            bad(
                self,
                q.span,
                format!("`{}(…)` qualifies payload struct fields only", q.name),
            );
            return;
        }
        for (q, stages) in &d.access {
            if q.name != "read" && q.name != "write" {
                bad(
                    self,
                    q.span,
                    format!("unknown payload access qualifier `{}`", q.name),
                );
            }
            for st in stages {
                if !matches!(
                    st.name.as_str(),
                    "anyhit" | "closesthit" | "miss" | "caller"
                ) {
                    bad(
                        self,
                        st.span,
                        format!("`{}` is not a payload stage", st.name),
                    );
                }
            }
        }
        for which in ["read", "write"] {
            let n = d.access.iter().filter(|(q, _)| q.name == which).count();
            if n != 1 {
                bad(
                    self,
                    d.name.span,
                    format!(
                        "field `{}` needs one `{which}(…)` qualifier, found {n}",
                        d.name.name
                    ),
                );
            }
        }
    }

    /// Bitfields (`uint a : 4;`, HLSL 2021) are reported, wherever they appear.
    pub(crate) fn no_bitfield(&mut self, d: &ast::Declarator) {
        if let Some((_, span)) = d.bitfield {
            self.error(
                Diagnostic::error(
                    "E0211",
                    span,
                    format!("a bitfield outside a struct: `{}`", d.name.name),
                )
                .with_label("bitfield width")
                .with_note("bitfields are struct fields (HLSL 2021)"),
            );
        }
    }

    /// Whether a matrix member is `row_major`: by its own modifier, else by the current
    /// `#pragma pack_matrix`.
    pub(super) fn row_major(&self, modifiers: &[(ast::Modifier, Span)]) -> bool {
        let has = |m: ast::Modifier| modifiers.iter().any(|(x, _)| *x == m);
        has(ast::Modifier::RowMajor) || (self.pack_row_major && !has(ast::Modifier::ColumnMajor))
    }

    /// `static const float w[] = { … };`: the array type its initializer list sizes. The list is
    /// lowered once in a scratch function just to count its values (diagnostics come from the
    /// real initialization in `$static_init`).
    pub(super) fn unsized_static(
        &mut self,
        base: &ir::Type,
        d: &ast::Declarator,
    ) -> Option<ir::Type> {
        let scratch = ir::Function {
            name: "$size".into(),
            params: vec![],
            ret: ir::Type::Void,
            locals: vec![],
            exprs: vec![],
            body: vec![],
            span: d.span,
        };
        let mut cx = expr::FnCx::new(ir::FuncId(u32::MAX), scratch);
        cx.global_only = 1;
        let before = self.diags.len();
        let r = self.unsized_array(&mut cx, base, d).map(|(t, _)| t);
        if r.is_some() {
            self.diags.truncate(before);
        }
        r
    }
}

impl Sema<'_> {
    /// `groupshared T name[N];`: one copy per thread group, in the group's block.
    pub(super) fn groupshared_global(&mut self, v: &ast::VarDecl, ty: &ir::Type) {
        for d in &v.declarators {
            self.no_bitfield(d);
            let poison = |s: &mut Self| {
                s.globals.insert(
                    s.qualify(&d.name.name),
                    GlobalName::Global(ir::GlobalId(u32::MAX), ir::Type::Void),
                );
            };
            let Some(ty) = self.array_type(ty.clone(), d) else {
                poison(self);
                continue;
            };
            if !self.is_numeric_aggregate(&ty) {
                self.error(
                    Diagnostic::error(
                        "E0250",
                        d.span,
                        format!(
                            "`groupshared` variables hold numbers: `{}` is a `{}`",
                            d.name.name,
                            self.type_str(&ty)
                        ),
                    )
                    .with_label("not numeric data"),
                );
                poison(self);
                continue;
            }
            if let Some(init) = &d.init {
                // DXC ignores the initializer too (with a warning).
                self.error(
                    Diagnostic::warning(
                        "W0005",
                        init.span,
                        "the initializer of a `groupshared` variable is ignored",
                    )
                    .with_label("ignored")
                    .with_note("groupshared memory is zeroed when a group starts here; on a GPU it starts undefined: write it from the group's threads, then `GroupMemoryBarrierWithGroupSync()`"),
                );
            }
            let offset = self
                .module
                .groupshared_size
                .next_multiple_of(self.module.align_of(&ty));
            let end = offset + self.module.size_of(&ty).max(4);
            if end > dxr_abi::MAX_GROUPSHARED_BYTES {
                self.error(
                    Diagnostic::error(
                        "E0250",
                        d.span,
                        format!(
                            "`groupshared` memory would take {end} bytes; D3D12 allows {} per thread group",
                            dxr_abi::MAX_GROUPSHARED_BYTES
                        ),
                    )
                    .with_label("over the limit"),
                );
                poison(self);
                continue;
            }
            self.module.groupshared_size = end;
            let g = ir::GlobalId(self.module.globals.len() as u32);
            self.module.globals.push(ir::Global {
                name: self.qualify(&d.name.name),
                kind: ir::GlobalKind::GroupShared {
                    offset,
                    ty: ty.clone(),
                },
            });
            self.define_global(&d.name, GlobalName::Global(g, ty));
        }
    }
}

/// Elements of one resource array (bounded or unbounded): one binding slot each.
pub(crate) const MAX_RESOURCE_ARRAY: u32 = 65536;
