//! Function and struct templates: argument binding, deduction and instantiation.

use super::*;

impl<'a> Sema<'a> {
    /// Makes template parameters name types; returns what they shadowed.
    /// Constant parameters become constants of the current namespace (like enumerators).
    pub(super) fn bind_types(&mut self, bindings: &[(String, TArg)]) -> Vec<Shadowed> {
        bindings
            .iter()
            .map(|(n, a)| match a {
                TArg::Type(t) => Shadowed::Type(n.clone(), self.types.insert(n.clone(), t.clone())),
                TArg::Const(v) => {
                    let q = self.qualify(n);
                    let old = self.globals.insert(q.clone(), GlobalName::Enum(*v));
                    Shadowed::Global(q, old)
                }
            })
            .collect()
    }

    pub(super) fn unbind_types(&mut self, saved: Vec<Shadowed>) {
        for s in saved.into_iter().rev() {
            match s {
                Shadowed::Type(n, Some(t)) => {
                    self.types.insert(n, t);
                }
                Shadowed::Type(n, None) => {
                    self.types.remove(&n);
                }
                Shadowed::Global(n, Some(g)) => {
                    self.globals.insert(n, g);
                }
                Shadowed::Global(n, None) => {
                    self.globals.remove(&n);
                }
            }
        }
    }

    /// A written template argument for a parameter that is a constant (`is_const`) or a type:
    /// a type, or a constant integer in the range of `int`. Reports a mismatch.
    pub(crate) fn template_arg(&mut self, a: &ast::TemplateArg, is_const: bool) -> Option<TArg> {
        match (a, is_const) {
            (ast::TemplateArg::Type(tr), false) => self.resolve_type(tr).map(TArg::Type),
            (ast::TemplateArg::Expr(e), true) => {
                let v = self.const_i64(e)?;
                match i32::try_from(v).or_else(|_| u32::try_from(v).map(|u| u as i32)) {
                    Ok(v) => Some(TArg::Const(v)),
                    Err(_) => {
                        self.error(
                            Diagnostic::error("E0209", e.span, format!("{v} is out of range here"))
                                .with_label("a constant template argument is a 32-bit integer"),
                        );
                        None
                    }
                }
            }
            (ast::TemplateArg::Type(tr), true) => {
                // An identifier the parser took for a type may still name a constant.
                if tr.args.is_empty() && self.lookup_global(&tr.name.name).is_some() {
                    let e = ast::Expr {
                        kind: ast::ExprKind::Ident(tr.name.clone()),
                        span: tr.span,
                    };
                    return self.template_arg(&ast::TemplateArg::Expr(e), true);
                }
                self.error(
                    Diagnostic::error(
                        "E0246",
                        tr.span,
                        "this template parameter is a constant: give a constant integer",
                    )
                    .with_label("a type"),
                );
                None
            }
            (ast::TemplateArg::Expr(e), false) => {
                self.error(
                    Diagnostic::error(
                        "E0246",
                        e.span,
                        "this template parameter is a type: give a type",
                    )
                    .with_label("not a type"),
                );
                None
            }
        }
    }

    /// How template arguments are shown in instance names: `float, 3`.
    pub(crate) fn show_targs(&self, args: &[TArg]) -> String {
        args.iter()
            .map(|a| match a {
                TArg::Type(t) => self.module.type_name(t),
                TArg::Const(v) => v.to_string(),
            })
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The function templates `name` may stand for, with their qualified name.
    pub(super) fn lookup_fn_templates(&self, name: &str) -> Option<(String, Vec<FnTemplate<'a>>)> {
        self.scoped_names(name.trim_start_matches("::"))
            .into_iter()
            .find_map(|n| self.fn_templates.get(&n).map(|t| (n.clone(), t.clone())))
    }

    /// The instance of a function with resource parameters for the resources `args` names
    /// (parameter name → global), declared on first use like a template instance.
    pub(super) fn instantiate_with_resources(
        &mut self,
        qname: &str,
        t: &FnTemplate<'a>,
        args: Vec<(String, ir::GlobalId)>,
        by_value: Vec<String>,
        this: Option<ir::StructId>,
    ) -> Option<ir::FuncId> {
        // Overloads share a name: the key names the declaration.
        let key = (
            format!("{qname}@{}:{}", t.decl.span.file.0, t.decl.span.start),
            args.iter()
                .map(|(n, g)| (n.clone(), *g))
                .collect::<Vec<_>>(),
            by_value.clone(),
        );
        if let Some(id) = self.resource_instances.get(&key) {
            return Some(*id);
        }
        let saved_ns = std::mem::replace(&mut self.cur_ns, t.ns.clone());
        self.resource_params = args.clone();
        self.resource_value_params = by_value.into_iter().collect();
        let id = self.declare_function(t.decl, this);
        self.resource_params.clear();
        self.resource_value_params.clear();
        self.cur_ns = saved_ns;
        let id = id?;
        if let Some(v) = self.functions.get_mut(qname) {
            v.retain(|f| *f != id);
            if v.is_empty() {
                self.functions.remove(qname);
            }
        }
        let shown: Vec<String> = args
            .iter()
            .map(|(_, g)| self.module.global(*g).name.clone())
            .collect();
        self.module.functions[id.0 as usize].name = format!("{qname}[{}]", shown.join(", "));
        let aliases = args
            .iter()
            .map(|(n, g)| {
                let ty = match &self.module.global(*g).kind {
                    ir::GlobalKind::Resource { ty, .. } => ir::Type::Resource(ty.clone()),
                    _ => ir::Type::Void,
                };
                (n.clone(), *g, ty)
            })
            .collect();
        self.resource_instances.insert(key, id);
        self.pending.push(Body {
            id,
            decl: t.decl,
            ns: t.ns.clone(),
            this,
            bindings: Vec::new(),
            aliases,
            depth: self.instance_depth + 1,
        });
        Some(id)
    }

    /// The functions with resource parameters `name` may stand for.
    pub(super) fn lookup_resource_fns(&self, name: &str) -> Option<(String, Vec<FnTemplate<'a>>)> {
        self.scoped_names(name.trim_start_matches("::"))
            .into_iter()
            .find_map(|n| self.resource_fns.get(&n).map(|t| (n.clone(), t.clone())))
    }

    /// The instance of template `t` (named `qname`) for `args`, declared on first use; its body
    /// is lowered after the current function.
    pub(super) fn instantiate(
        &mut self,
        qname: &str,
        t: &FnTemplate<'a>,
        args: Vec<TArg>,
    ) -> Option<ir::FuncId> {
        let key = (qname.to_string(), args.clone());
        if let Some(id) = self.instances.get(&key) {
            return Some(*id);
        }
        if self.instance_depth >= MAX_INSTANTIATION_DEPTH {
            self.error(
                Diagnostic::error(
                    "E0246",
                    t.decl.name.span,
                    format!(
                        "instantiating `{qname}` nests more than {MAX_INSTANTIATION_DEPTH} templates deep"
                    ),
                )
                .with_label("each instance asks for a new one"),
            );
            return None;
        }
        let bindings: Vec<(String, TArg)> = t.params.iter().cloned().zip(args.clone()).collect();
        let saved_ns = std::mem::replace(&mut self.cur_ns, t.ns.clone());
        let saved = self.bind_types(&bindings);
        let id = self.declare_function(t.decl, None);
        self.unbind_types(saved);
        self.cur_ns = saved_ns;
        let id = id?;
        // An instance is not an overload of the plain name: calls go through the template.
        if let Some(v) = self.functions.get_mut(qname) {
            v.retain(|f| *f != id);
            if v.is_empty() {
                self.functions.remove(qname);
            }
        }
        self.module.functions[id.0 as usize].name = format!("{qname}<{}>", self.show_targs(&args));
        self.instances.insert(key, id);
        self.pending.push(Body {
            id,
            decl: t.decl,
            ns: t.ns.clone(),
            this: None,
            bindings,
            aliases: Vec::new(),
            depth: self.instance_depth + 1,
        });
        Some(id)
    }

    /// The instance of member function template `t` of struct `sid` for `args`.
    pub(super) fn instantiate_method(
        &mut self,
        sid: ir::StructId,
        t: &FnTemplate<'a>,
        args: Vec<TArg>,
    ) -> Option<ir::FuncId> {
        let key = (sid, t.decl.name.name.clone(), args.clone());
        if let Some(id) = self.method_instances.get(&key) {
            return Some(*id);
        }
        let bindings: Vec<(String, TArg)> = t.params.iter().cloned().zip(args.clone()).collect();
        let saved_ns = std::mem::replace(&mut self.cur_ns, t.ns.clone());
        let saved = self.bind_types(&bindings);
        let id = self.declare_function(t.decl, Some(sid));
        self.unbind_types(saved);
        self.cur_ns = saved_ns;
        let id = id?;
        let name = &self.module.functions[id.0 as usize].name;
        self.module.functions[id.0 as usize].name = format!("{name}<{}>", self.show_targs(&args));
        self.method_instances.insert(key, id);
        self.pending.push(Body {
            id,
            decl: t.decl,
            ns: t.ns.clone(),
            this: Some(sid),
            bindings,
            aliases: Vec::new(),
            depth: self.instance_depth + 1,
        });
        Some(id)
    }

    /// The struct template `name` may stand for, with its qualified name.
    pub(super) fn lookup_struct_template(
        &self,
        name: &str,
    ) -> Option<(String, StructTemplate<'a>)> {
        self.scoped_names(name.trim_start_matches("::"))
            .into_iter()
            .find_map(|n| {
                self.struct_templates
                    .get(&n)
                    .map(|t| (n.clone(), t.clone()))
            })
    }

    /// `Pair<float>`: the instance of a struct template, declared on first use with its
    /// methods (whose bodies are lowered later, like function template instances).
    pub(super) fn instantiate_struct(
        &mut self,
        qname: &str,
        t: &StructTemplate<'a>,
        args: Vec<TArg>,
    ) -> Option<ir::Type> {
        let key = (qname.to_string(), args.clone());
        if let Some(ty) = self.struct_instances.get(&key) {
            return Some(ty.clone());
        }
        let display = format!("{}<{}>", t.decl.name.name, self.show_targs(&args));
        if self.instantiating_structs.contains(&key) {
            // `template<typename T> struct A { A<T> x; }`: a struct cannot hold itself.
            self.error(
                Diagnostic::error(
                    "E0203",
                    t.decl.name.span,
                    format!("`{display}` contains itself"),
                )
                .with_label("recursive struct"),
            );
            return None;
        }
        self.instantiating_structs.push(key.clone());
        let bindings: Vec<(String, TArg)> = t.params.iter().cloned().zip(args).collect();
        let saved_ns = std::mem::replace(&mut self.cur_ns, t.ns.clone());
        let saved = self.bind_types(&bindings);
        let inst_qname = self.qualify(&display);
        let id = self.declare_struct_named(t.decl, inst_qname.clone(), display);
        if let Some(sid) = id {
            let ty = ir::Type::Struct(sid);
            self.struct_instances.insert(key.clone(), ty.clone());
            let mut bodies = Vec::new();
            self.declare_methods_of(t.decl, sid, inst_qname, &mut bodies);
            for mut b in bodies {
                b.bindings = bindings.clone();
                b.depth = self.instance_depth + 1;
                self.pending.push(b);
            }
        }
        self.unbind_types(saved);
        self.cur_ns = saved_ns;
        self.instantiating_structs.retain(|k| *k != key);
        id.map(ir::Type::Struct)
    }
}
