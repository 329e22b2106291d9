//! Calls of function templates and member function templates: deduction and instantiation.

use super::*;

impl Sema<'_> {
    /// Whether `name` (as written, resolved from the current namespace) names a template.
    pub(super) fn is_template_name(&self, name: &str) -> bool {
        let name = name.trim_start_matches("::");
        self.scoped_names(name)
            .iter()
            .any(|n| self.template_names.contains(n))
    }

    /// `buf.Load<T>(address)` and `buf.Store<T>(address, value)` on byte-address buffers
    /// (SM 6.2): T is read or written C-like (4-byte words, no padding) from that byte address.
    pub(super) fn template_method_call(
        &mut self,
        cx: &mut FnCx,
        base: &ast::Expr,
        m: &ast::Ident,
        targs: &[ast::TemplateArg],
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let recv = self.expr(cx, base);
        if let Val::Place(p, Type::Struct(s)) = &recv {
            if Some(*s) == self.hit_object {
                return self.hit_object_get_attributes_of(cx, p.clone(), m, targs, args, span);
            }
        }
        // A member function template, with explicit arguments: `s.Get<float>()`.
        if let Val::Place(place, Type::Struct(sid)) = &recv {
            let found = self.method_templates.get(sid).and_then(|ts| {
                ts.iter()
                    .find(|(n, t)| *n == m.name && t.params.len() == targs.len())
                    .map(|(_, t)| t.clone())
            });
            if let Some(t) = found {
                let mut bound = Vec::new();
                for (a, is_const) in targs.iter().zip(&t.consts) {
                    match self.template_arg(a, *is_const) {
                        Some(v) => bound.push(v),
                        None => return Val::Poison,
                    }
                }
                let Some(fid) = self.instantiate_method(*sid, &t, bound) else {
                    return Val::Poison;
                };
                let recv = Some((place.clone(), Type::Struct(*sid)));
                return self.user_call(cx, &[fid], m, args, span, recv);
            }
        }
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
            // A buffer held in memory (a local, a field, a descriptor-heap entry): bound
            // through an alias.
            Val::Place(p, Type::Resource(rt @ ir::ResourceType::ByteAddress { writable })) => {
                (self.materialize_resource(cx, p, &rt, base.span), writable)
            }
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

    /// A call of a function template: explicit arguments first, the rest deduced from the
    /// arguments passed for parameters declared as a bare template parameter; then the
    /// instance for those types is called like any function.
    pub(super) fn template_call(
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
                        // `T v[3]` given a `float3[3]`: T is the element type.
                        let mut at = at;
                        for _ in &p.array {
                            match at {
                                Type::Array(elem, _) => at = *elem,
                                _ => break,
                            }
                        }
                        bind(&mut bound, i, TArg::Type(at), self);
                    }
                    continue;
                }
                // `RayQuery<F>` given a `RayQuery<RAY_FLAG_…>`: F is its flags.
                if let (Type::RayQuery(flags), "RayQuery") = (&at, p.ty.name.name.as_str()) {
                    let written = match p.ty.args.first() {
                        Some(ast::TemplateArg::Type(tr)) if tr.args.is_empty() => {
                            Some(&tr.name.name)
                        }
                        Some(ast::TemplateArg::Expr(ast::Expr {
                            kind: ast::ExprKind::Ident(id),
                            ..
                        })) => Some(&id.name),
                        _ => None,
                    };
                    if let Some(i) = written.and_then(|n| param_index(n, true)) {
                        bind(&mut bound, i, TArg::Const(*flags as i32), self);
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
}
