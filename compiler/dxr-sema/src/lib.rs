//! Name resolution, type checking and lowering from the syntax tree to the IR.
//!
//! [`lower`] works through the whole file even after errors: an expression that failed to type
//! becomes a poison value that silences follow-on errors, so every independent mistake is
//! reported once. It returns the module and every diagnostic; the module is only meant for code
//! generation when no diagnostic is an error.

mod call;
mod check;
mod expr;
mod stmt;
mod types;

use dxr_diag::{suggest, Diagnostic, Span};
use dxr_ir as ir;
use dxr_syntax::ast;
use std::collections::{HashMap, HashSet};

pub use call::math_intrinsics;
pub use types::{cbuffer_layout, BUILTIN_STRUCTS};

/// What a name at module scope refers to.
#[derive(Clone, Debug)]
enum GlobalName {
    /// A resource or constant-buffer field.
    Global(ir::GlobalId, ir::Type),
    /// A `static const` whose initializer is re-lowered at each use (it is pure).
    Const(usize),
    /// A predefined constant (`RAY_FLAG_*`, `HIT_KIND_*`).
    Builtin(u32),
    /// An enumerator.
    Enum(i32),
    /// A `ConstantBuffer<S>`: its members are the globals named `name.member`.
    View(ir::StructId),
    /// An array of resources: one global (and binding slot) per element. `true` for an
    /// unbounded array (`T name[]`), whose size the run gives ([`LowerOptions::array_sizes`]).
    ResourceArray(Vec<ir::GlobalId>, ir::Type, bool),
}

#[derive(Clone, Debug)]
struct ConstDecl<'a> {
    ty: ir::Type,
    init: &'a ast::Expr,
    span: Span,
}

/// A function signature known before bodies are lowered.
#[derive(Clone, Debug)]
struct Signature<'a> {
    /// Default arguments, per parameter.
    defaults: Vec<Option<&'a ast::Expr>>,
    params: Vec<ir::Param>,
    ret: ir::Type,
    span: Span,
}

/// Facts sema records for the stage and call-graph checks.
#[derive(Clone, Debug, Default)]
pub struct FunctionFacts {
    /// Intrinsics used directly, with their call spans.
    pub intrinsics: Vec<(dxr_abi::Intrinsic, Span)>,
    /// User functions called, with their call spans.
    pub calls: Vec<(ir::FuncId, Span)>,
    /// The attribute struct of each `ReportHit`, with its argument's span.
    pub report_hits: Vec<(ir::StructId, Span)>,
}

/// A function body to lower once every declaration is known.
struct Body<'a> {
    id: ir::FuncId,
    decl: &'a ast::FunctionDecl,
    /// The namespace (or `Struct` for methods) it was declared in.
    ns: String,
    /// For methods: the struct `this` refers to.
    this: Option<ir::StructId>,
    /// For template instances: the template parameters' arguments.
    bindings: Vec<(String, TArg)>,
    /// For instances of functions with resource parameters: each such parameter's resource.
    aliases: Vec<(String, ir::GlobalId, ir::Type)>,
    /// How many instantiations led here (0 for written functions).
    depth: u32,
}

/// A function template: instantiated per set of template arguments at its calls.
#[derive(Clone)]
struct FnTemplate<'a> {
    params: Vec<String>,
    /// Per parameter: whether it is a constant (`uint N`) rather than a type.
    consts: Vec<bool>,
    decl: &'a ast::FunctionDecl,
    ns: String,
}

/// Whether a written type names a resource (resources are built-in object types).
pub(crate) fn is_resource_type_name(n: &str) -> bool {
    const VALUE_TYPES: &[&str] = &[
        "void",
        "vector",
        "matrix",
        "RayDesc",
        "BuiltInTriangleIntersectionAttributes",
        "RayQuery",
        "ConstantBuffer",
    ];
    dxr_syntax::OBJECT_TYPES.contains(&n) && !VALUE_TYPES.contains(&n)
}

/// Whether a function takes a resource.
fn has_resource_params(f: &ast::FunctionDecl) -> bool {
    f.params
        .iter()
        .any(|p| is_resource_type_name(&p.ty.name.name))
}

/// How deep template instances may ask for further instances (a template that always needs a
/// bigger type would never stop).
const MAX_INSTANTIATION_DEPTH: u32 = 64;

/// A struct template: instantiated per set of template arguments where a type names it.
#[derive(Clone)]
struct StructTemplate<'a> {
    params: Vec<String>,
    /// Per parameter: whether it is a constant (`uint N`) rather than a type.
    consts: Vec<bool>,
    decl: &'a ast::StructDecl,
    ns: String,
}

/// What binding template parameters shadowed, restored afterwards.
enum Shadowed {
    Type(String, Option<ir::Type>),
    Global(String, Option<GlobalName>),
}

/// A template argument: a type, or the value of a constant parameter.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) enum TArg {
    Type(ir::Type),
    Const(i32),
}

/// A constant-buffer member being laid out.
struct CBufferMember {
    name: ast::Ident,
    ty: ir::Type,
    /// The type's span, for errors.
    span: Span,
    row_major: bool,
    /// `packoffset`: byte offset and its span.
    pack: Option<(u32, Span)>,
}

struct Sema<'a> {
    /// `const` integer locals of the function being lowered with constant initializers, for
    /// constant expressions (`const uint N = 4; float a[N];`).
    local_consts: HashMap<String, i64>,
    /// Namespaces named by `using namespace N;`, searched after the enclosing ones.
    using_namespaces: Vec<String>,
    /// The default matrix packing `#pragma pack_matrix` set (`column_major` until one does).
    pack_row_major: bool,
    /// `static const` aggregates: statics that may not be written.
    const_statics: HashSet<ir::GlobalId>,
    /// Interfaces by qualified name.
    interfaces: HashMap<String, &'a ast::StructDecl>,
    /// Each derived struct's base struct.
    base_of: HashMap<ir::StructId, ir::StructId>,
    /// Every method a struct has, inherited ones first (overridden ones left out), for the
    /// structs that derive from it.
    struct_methods: HashMap<ir::StructId, Vec<&'a ast::FunctionDecl>>,
    /// Descriptor counts of unbounded resource arrays, by name.
    array_sizes: HashMap<String, u32>,
    /// The namespace being declared or lowered (`A::B`), for qualified names and lookup.
    cur_ns: String,
    /// Methods by struct: (name, function).
    methods: HashMap<ir::StructId, Vec<(String, ir::FuncId)>>,
    module: ir::Module,
    diags: Vec<Diagnostic>,
    /// Named types: user structs and typedefs.
    types: HashMap<String, ir::Type>,
    /// Names declared by (unsupported) struct templates: uses are not reported again.
    template_names: HashSet<String>,
    /// Function templates by qualified name.
    fn_templates: HashMap<String, Vec<FnTemplate<'a>>>,
    /// Functions with resource parameters (instantiated per resource argument), by name.
    resource_fns: HashMap<String, Vec<FnTemplate<'a>>>,
    /// Their instances by name and resource arguments.
    resource_instances: HashMap<(String, Vec<ir::GlobalId>), ir::FuncId>,
    /// While declaring such an instance: its resource parameters' globals, by name.
    resource_params: Vec<(String, ir::GlobalId)>,
    /// While lowering such an instance: the aliases its body sees.
    current_aliases: Vec<(String, ir::GlobalId, ir::Type)>,
    /// The next resource-array alias number (`textures[i]` with a run-time `i`).
    next_alias: u32,
    /// The instantiation depth of the body being lowered.
    instance_depth: u32,
    /// Instances by template name and argument types.
    instances: HashMap<(String, Vec<TArg>), ir::FuncId>,
    /// Where each subobject is declared, for diagnostics.
    subobject_spans: HashMap<String, Span>,
    /// Struct templates by qualified name.
    struct_templates: HashMap<String, StructTemplate<'a>>,
    /// Struct instances by template name and argument types.
    struct_instances: HashMap<(String, Vec<TArg>), ir::Type>,
    /// Struct instances being declared (to catch a struct that contains itself).
    instantiating_structs: Vec<(String, Vec<TArg>)>,
    /// Instance bodies still to lower.
    pending: Vec<Body<'a>>,
    globals: HashMap<String, GlobalName>,
    consts: Vec<ConstDecl<'a>>,
    functions: HashMap<String, Vec<ir::FuncId>>,
    signatures: Vec<Signature<'a>>,
    facts: Vec<FunctionFacts>,
    next_slot: u32,
    /// Constants being expanded, to catch `static const int a = a;`.
    expanding: Vec<usize>,
    /// Where each user struct's fields are declared (for warnings).
    field_spans: HashMap<u32, Vec<Span>>,
    /// Bitfields by (struct, name): where their bits live.
    pub(crate) bitfields: HashMap<(u32, String), BitField>,
    /// `static` globals with their initializers, lowered into `Module::static_init`.
    static_inits: Vec<(ir::GlobalId, ir::Type, Option<&'a ast::Expr>, Span, String)>,
    /// Plain globals, which go to the implicit `$Globals` constant buffer.
    implicit_globals: Vec<CBufferMember>,
}

/// The result of lowering one file.
pub struct Lowered {
    /// The module (complete only when there are no errors).
    pub module: ir::Module,
    /// Every problem found.
    pub diagnostics: Vec<Diagnostic>,
    /// Per-function facts, indexed like `module.functions`.
    pub facts: Vec<FunctionFacts>,
}

/// What lowering needs to know beyond the source.
#[derive(Clone, Debug, Default)]
pub struct LowerOptions {
    /// Descriptor counts of unbounded resource arrays (`Texture2D t[]`) by name; an array not
    /// named here has none, so every element reads as unbound.
    pub array_sizes: HashMap<String, u32>,
}

/// Lowers a parsed file to IR.
pub fn lower(file: &ast::File) -> Lowered {
    lower_with(file, &LowerOptions::default())
}

/// Lowers a parsed file to IR with options.
pub fn lower_with(file: &ast::File, opts: &LowerOptions) -> Lowered {
    let mut s = Sema {
        array_sizes: opts.array_sizes.clone(),
        interfaces: HashMap::new(),
        local_consts: HashMap::new(),
        using_namespaces: Vec::new(),
        pack_row_major: false,
        const_statics: HashSet::new(),
        base_of: HashMap::new(),
        struct_methods: HashMap::new(),
        cur_ns: String::new(),
        methods: HashMap::new(),
        module: ir::Module::default(),
        diags: Vec::new(),
        types: HashMap::new(),
        template_names: HashSet::new(),
        fn_templates: HashMap::new(),
        resource_fns: HashMap::new(),
        resource_instances: HashMap::new(),
        resource_params: Vec::new(),
        current_aliases: Vec::new(),
        next_alias: 0,
        instance_depth: 0,
        instances: HashMap::new(),
        struct_templates: HashMap::new(),
        subobject_spans: HashMap::new(),
        struct_instances: HashMap::new(),
        instantiating_structs: Vec::new(),
        pending: Vec::new(),
        globals: HashMap::new(),
        consts: Vec::new(),
        functions: HashMap::new(),
        signatures: Vec::new(),
        facts: Vec::new(),
        next_slot: 0,
        expanding: Vec::new(),
        implicit_globals: Vec::new(),
        static_inits: Vec::new(),
        field_spans: HashMap::new(),
        bitfields: HashMap::new(),
    };
    for (i, (name, fields)) in BUILTIN_STRUCTS.iter().enumerate() {
        s.module.structs.push(ir::StructDef {
            name: name.to_string(),
            fields: fields
                .iter()
                .map(|(n, k, c)| (n.to_string(), ir::Type::vec(*k, *c)))
                .collect(),
        });
        s.types
            .insert(name.to_string(), ir::Type::Struct(ir::StructId(i as u32)));
    }
    for (i, (name, _)) in dxr_abi::CONSTANTS.iter().enumerate() {
        s.globals
            .insert(name.to_string(), GlobalName::Builtin(i as u32));
    }
    // Module-scope declarations in order (HLSL requires declaration before use), then bodies.
    let mut bodies = Vec::new();
    s.declare_items(&file.items, &mut bodies);
    s.declare_implicit_globals();
    s.lower_static_init();
    for b in bodies {
        s.cur_ns = b.ns;
        s.lower_function(b.id, b.decl, b.this);
    }
    // Template instances, including those other instances ask for.
    while let Some(b) = s.pending.pop() {
        s.cur_ns = b.ns;
        let saved = s.bind_types(&b.bindings);
        s.current_aliases = b.aliases;
        s.instance_depth = b.depth;
        s.lower_function(b.id, b.decl, b.this);
        s.instance_depth = 0;
        s.current_aliases.clear();
        s.unbind_types(saved);
    }
    s.cur_ns.clear();
    // Every entry runs the static initializers first: check them in each entry's stage.
    if let Some(init) = s.module.static_init {
        let span = s.module.function(init).span;
        for e in s.module.entries.clone() {
            s.facts[e.func.0 as usize].calls.push((init, span));
        }
    }
    check::check_module(&mut s);
    Lowered {
        module: s.module,
        diagnostics: s.diags,
        facts: s.facts,
    }
}

impl<'a> Sema<'a> {
    fn error(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    fn declare_items(&mut self, items: &'a [ast::Item], bodies: &mut Vec<Body<'a>>) {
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

    /// Makes template parameters name types; returns what they shadowed.
    /// Constant parameters become constants of the current namespace (like enumerators).
    fn bind_types(&mut self, bindings: &[(String, TArg)]) -> Vec<Shadowed> {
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

    fn unbind_types(&mut self, saved: Vec<Shadowed>) {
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
    fn lookup_fn_templates(&self, name: &str) -> Option<(String, Vec<FnTemplate<'a>>)> {
        self.scoped_names(name.trim_start_matches("::"))
            .into_iter()
            .find_map(|n| self.fn_templates.get(&n).map(|t| (n.clone(), t.clone())))
    }

    /// The instance of a function with resource parameters for the resources `args` names
    /// (parameter name → global), declared on first use like a template instance.
    fn instantiate_with_resources(
        &mut self,
        qname: &str,
        t: &FnTemplate<'a>,
        args: Vec<(String, ir::GlobalId)>,
    ) -> Option<ir::FuncId> {
        let key = (
            qname.to_string(),
            args.iter().map(|(_, g)| *g).collect::<Vec<_>>(),
        );
        if let Some(id) = self.resource_instances.get(&key) {
            return Some(*id);
        }
        let saved_ns = std::mem::replace(&mut self.cur_ns, t.ns.clone());
        self.resource_params = args.clone();
        let id = self.declare_function(t.decl, None);
        self.resource_params.clear();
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
            this: None,
            bindings: Vec::new(),
            aliases,
            depth: self.instance_depth + 1,
        });
        Some(id)
    }

    /// The functions with resource parameters `name` may stand for.
    fn lookup_resource_fns(&self, name: &str) -> Option<(String, Vec<FnTemplate<'a>>)> {
        self.scoped_names(name.trim_start_matches("::"))
            .into_iter()
            .find_map(|n| self.resource_fns.get(&n).map(|t| (n.clone(), t.clone())))
    }

    /// The instance of template `t` (named `qname`) for `args`, declared on first use; its body
    /// is lowered after the current function.
    fn instantiate(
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

    /// `name` in the current namespace.
    fn qualify(&self, name: &str) -> String {
        if self.cur_ns.is_empty() {
            name.to_string()
        } else {
            format!("{}::{name}", self.cur_ns)
        }
    }

    /// The names `name` may stand for from the current namespace, innermost first.
    fn scoped_names(&self, name: &str) -> Vec<String> {
        let mut out = Vec::new();
        let mut ns = self.cur_ns.as_str();
        loop {
            if ns.is_empty() {
                out.push(name.to_string());
                for u in &self.using_namespaces {
                    out.push(format!("{u}::{name}"));
                }
                return out;
            }
            out.push(format!("{ns}::{name}"));
            ns = ns.rsplit_once("::").map(|(a, _)| a).unwrap_or("");
        }
    }

    fn lookup_global(&self, name: &str) -> Option<GlobalName> {
        self.scoped_names(name)
            .iter()
            .find_map(|n| self.globals.get(n).cloned())
    }

    fn lookup_type(&self, name: &str) -> Option<ir::Type> {
        self.scoped_names(name)
            .iter()
            .find_map(|n| self.types.get(n).cloned())
    }

    fn lookup_functions(&self, name: &str) -> Option<Vec<ir::FuncId>> {
        self.scoped_names(name)
            .iter()
            .find_map(|n| self.functions.get(n).cloned())
    }

    fn declare_enum(&mut self, e: &ast::EnumDecl) {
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

    fn declare_methods(&mut self, st: &'a ast::StructDecl, bodies: &mut Vec<Body<'a>>) {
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
    fn base_struct(&self, st: &ast::StructDecl) -> Option<ir::StructId> {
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
    fn declare_methods_of(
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

    /// Type names for "did you mean": the file's own first, then built-ins by how often DXR
    /// shaders use them, then the rest.
    fn all_type_names(&self) -> Vec<String> {
        const COMMON: &[&str] = &[
            "RWTexture2D",
            "Texture2D",
            "RaytracingAccelerationStructure",
            "RayDesc",
            "BuiltInTriangleIntersectionAttributes",
            "StructuredBuffer",
            "RWStructuredBuffer",
            "AppendStructuredBuffer",
            "ConsumeStructuredBuffer",
            "ByteAddressBuffer",
            "RWByteAddressBuffer",
            "SamplerState",
            "ConstantBuffer",
            "float4",
            "float3",
            "float2",
            "float",
            "uint",
            "uint2",
            "uint3",
            "uint4",
            "int",
            "int2",
            "int3",
            "int4",
            "bool",
            "half",
            "double",
        ];
        let mut user: Vec<String> = self.types.keys().cloned().collect();
        user.sort();
        let mut names = user;
        names.extend(COMMON.iter().map(|s| s.to_string()));
        names.extend(dxr_syntax::OBJECT_TYPES.iter().map(|s| s.to_string()));
        for s in ["bool", "int", "uint", "float", "half", "double"] {
            for n in 1..=4 {
                names.push(format!("{s}{n}"));
            }
        }
        let mut seen = std::collections::HashSet::new();
        names.retain(|n| seen.insert(n.clone()));
        names
    }

    fn unknown_type(&mut self, name: &ast::Ident) {
        let names = self.all_type_names();
        let hint = suggest(&name.name, names.iter().map(|s| s.as_str()));
        self.error(
            Diagnostic::error("E0201", name.span, format!("unknown type `{}`", name.name))
                .with_label("not a type in scope")
                .with_suggestion(hint),
        );
    }

    fn declare_struct(&mut self, st: &ast::StructDecl) {
        let qname = self.qualify(&st.name.name);
        self.declare_struct_named(st, qname, st.name.name.clone());
    }

    fn declare_struct_named(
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

    fn declare_struct_fields(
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

    /// The struct template `name` may stand for, with its qualified name.
    fn lookup_struct_template(&self, name: &str) -> Option<(String, StructTemplate<'a>)> {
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
    fn instantiate_struct(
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

    /// Applies a declarator's array dimensions to `ty`.
    fn array_type(&mut self, ty: ir::Type, d: &ast::Declarator) -> Option<ir::Type> {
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
            ty = ir::Type::Array(Box::new(ty), n);
        }
        Some(ty)
    }

    fn alloc_slot(&mut self) -> u32 {
        let s = self.next_slot;
        self.next_slot += 1;
        s
    }

    fn declare_cbuffer(&mut self, cb: &ast::CBufferDecl) {
        let mut members = Vec::new();
        for f in &cb.fields {
            for d in &f.declarators {
                self.no_bitfield(d);
            }
            let Some(ty) = self.resolve_type(&f.ty) else {
                continue;
            };
            let row_major = self.row_major(&f.modifiers);
            for d in &f.declarators {
                let Some(ty) = self.array_type(ty.clone(), d) else {
                    continue;
                };
                let pack = d.packoffset.as_ref().and_then(|p| self.packoffset(p));
                members.push(CBufferMember {
                    name: d.name.clone(),
                    ty,
                    span: f.ty.span,
                    row_major,
                    pack,
                });
            }
        }
        let slot = self.add_cbuffer(cb.name.name.clone(), members);
        self.record_register(slot, &cb.register);
    }

    /// `TriangleHitGroup G = { "AnyHit", "ClosestHit" };` and the other DXR subobjects:
    /// recorded for the pipeline (hit groups, shader and pipeline configs), their shape checked.
    fn declare_subobject(&mut self, v: &ast::VarDecl) {
        let kind = v.ty.name.name.clone();
        for d in &v.declarators {
            let mut args = Vec::new();
            let items: Vec<&ast::Expr> = match &d.init {
                Some(ast::Expr {
                    kind: ast::ExprKind::InitList(items),
                    ..
                }) => items.iter().collect(),
                Some(e) => vec![e],
                None => Vec::new(),
            };
            let mut ok = true;
            for e in items {
                match &e.kind {
                    ast::ExprKind::Str(s) => args.push(dxr_abi::SubobjectArg::Str(s.clone())),
                    _ => match self.const_i64(e) {
                        Some(i) => args.push(dxr_abi::SubobjectArg::Int(i)),
                        None => ok = false,
                    },
                }
            }
            let strs = args
                .iter()
                .filter(|a| matches!(a, dxr_abi::SubobjectArg::Str(_)))
                .count();
            let want: Option<(usize, bool)> = match kind.as_str() {
                "TriangleHitGroup" => Some((2, true)),
                "ProceduralPrimitiveHitGroup" => Some((3, true)),
                "RaytracingShaderConfig" => Some((2, false)),
                "RaytracingPipelineConfig" => Some((1, false)),
                "RaytracingPipelineConfig1" => Some((2, false)),
                _ => None,
            };
            if let (true, Some((n, strings))) = (ok, want) {
                if args.len() != n || (strings && strs != n) || (!strings && strs != 0) {
                    let what = match (strings, n) {
                        (true, _) => "strings",
                        (false, 1) => "integer",
                        (false, _) => "integers",
                    };
                    self.error(
                        Diagnostic::error("E0247", d.span, format!("a `{kind}` takes {n} {what}"))
                            .with_label(format!("{} given", args.len())),
                    );
                    ok = false;
                }
            }
            if ok {
                self.subobject_spans.insert(d.name.name.clone(), d.span);
                self.module.subobjects.push(dxr_abi::Subobject {
                    kind: kind.clone(),
                    name: d.name.name.clone(),
                    args,
                });
            }
        }
    }

    /// `ConstantBuffer<S> cb;`: a constant buffer whose members are read as `cb.member`.
    fn declare_constant_buffer(&mut self, v: &'a ast::VarDecl) {
        let sty = match v.ty.args.as_slice() {
            [ast::TemplateArg::Type(t)] => self.resolve_type(t),
            _ => {
                self.error(
                    Diagnostic::error("E0210", v.ty.span, "`ConstantBuffer` takes one struct type")
                        .with_label("expected ConstantBuffer<Struct>"),
                );
                None
            }
        };
        let Some(ir::Type::Struct(sid)) = sty else {
            if sty.is_some() {
                self.error(
                    Diagnostic::error(
                        "E0210",
                        v.ty.span,
                        "`ConstantBuffer<T>` needs a struct type",
                    )
                    .with_label("not a struct"),
                );
            }
            for d in &v.declarators {
                let n = self.qualify(&d.name.name);
                self.globals.insert(
                    n,
                    GlobalName::Global(ir::GlobalId(u32::MAX), ir::Type::Void),
                );
            }
            return;
        };
        let def = self.module.struct_def(sid).clone();
        for d in &v.declarators {
            let members = def
                .fields
                .iter()
                .map(|(n, t)| {
                    let ident = ast::Ident {
                        name: format!("{}.{n}", d.name.name),
                        span: d.name.span,
                    };
                    CBufferMember {
                        name: ident,
                        ty: t.clone(),
                        span: v.ty.span,
                        row_major: self.pack_row_major,
                        pack: None,
                    }
                })
                .collect();
            let slot = self.add_cbuffer(d.name.name.clone(), members);
            self.record_register(slot, &d.register);
            self.define_global(&d.name, GlobalName::View(sid));
        }
    }

    /// `packoffset(cN.comp)` → a byte offset.
    fn packoffset(&mut self, p: &ast::PackOffsetSpec) -> Option<(u32, Span)> {
        let reg = p
            .register
            .name
            .strip_prefix(['c', 'C'])
            .and_then(|n| n.parse::<u32>().ok());
        let comp = match p.component.as_ref().map(|c| c.name.as_str()) {
            None => Some(0),
            Some(c) => ["x", "y", "z", "w"]
                .iter()
                .position(|x| *x == c)
                .or_else(|| ["r", "g", "b", "a"].iter().position(|x| *x == c))
                .map(|i| i as u32 * 4),
        };
        match (reg, comp) {
            (Some(r), Some(c)) => Some((r * 16 + c, p.span)),
            _ => {
                self.error(
                    Diagnostic::error("E0245", p.span, "malformed `packoffset`")
                        .with_label("expected packoffset(cN) or packoffset(cN.x|y|z|w)"),
                );
                None
            }
        }
    }

    fn add_cbuffer(&mut self, name: String, members: Vec<CBufferMember>) -> u32 {
        let slot = self.alloc_slot();
        let mut offset = 0u32;
        let mut fields = Vec::new();
        let mut taken: Vec<(u32, u32, String)> = Vec::new();
        for CBufferMember {
            name: ident,
            ty,
            span: tspan,
            row_major,
            pack,
        } in members
        {
            if self.module.contains_64bit_matrix(&ty) {
                self.error(
                    Diagnostic::error(
                        "E0211",
                        tspan,
                        format!(
                            "`{}`: 64-bit matrices in constant buffers are not supported yet",
                            self.module.type_name(&ty)
                        ),
                    )
                    .with_label("64-bit matrix member")
                    .with_note(
                        "64-bit scalars and vectors are supported here; use an array of vectors",
                    ),
                );
                continue;
            }
            let Some((size, align_row)) = self.module.cbuffer_size(&ty, row_major) else {
                self.error(
                    Diagnostic::error(
                        "E0205",
                        tspan,
                        format!(
                            "`{}` cannot be a constant buffer member: only numeric scalars, vectors, matrices, and arrays and structs of them",
                            self.module.type_name(&ty)
                        ),
                    )
                    .with_label("unsupported member type"),
                );
                continue;
            };
            offset = match pack {
                Some((o, span)) => {
                    if (o % 16 != 0 && align_row) || (!align_row && o % 16 + size > 16) {
                        self.error(
                            Diagnostic::error(
                                "E0245",
                                span,
                                format!(
                                    "`{}` does not fit at this packoffset: it would straddle a 16-byte register",
                                    ident.name
                                ),
                            )
                            .with_label("misaligned"),
                        );
                    }
                    o
                }
                None => ir::cbuffer_place(
                    offset.next_multiple_of(ir::cbuffer_align(&ty)),
                    size,
                    align_row,
                ),
            };
            if let Some((_, _, other)) = taken
                .iter()
                .find(|(o, s, _)| offset < o + s && *o < offset + size)
            {
                self.error(
                    Diagnostic::error(
                        "E0245",
                        ident.span,
                        format!("`{}` overlaps `{other}` in the constant buffer", ident.name),
                    )
                    .with_label("overlapping packoffset"),
                );
            }
            taken.push((offset, size, ident.name.clone()));
            let g = ir::GlobalId(self.module.globals.len() as u32);
            self.module.globals.push(ir::Global {
                name: ident.name.clone(),
                kind: ir::GlobalKind::CBufferField {
                    slot,
                    offset,
                    ty: ty.clone(),
                    row_major,
                },
            });
            self.define_global(&ident, GlobalName::Global(g, ty));
            fields.push(g);
            offset += size;
        }
        let end = taken.iter().map(|(o, s, _)| o + s).max().unwrap_or(0);
        self.module.cbuffers.push(ir::CBuffer {
            name,
            slot,
            size: end.div_ceil(16) * 16,
            fields,
        });
        slot
    }

    /// Records `register(xN[, spaceM])` for a binding slot.
    fn record_register(&mut self, slot: u32, r: &Option<ast::RegisterSpec>) {
        let Some(r) = r else { return };
        let s = r.slot.name.as_str();
        let parsed = s
            .chars()
            .next()
            .filter(|c| "tubsTUBS".contains(*c))
            .and_then(|c| {
                s[1..]
                    .parse::<u32>()
                    .ok()
                    .map(|i| (c.to_ascii_lowercase(), i))
            });
        let space = match &r.space {
            None => Some(0),
            Some(sp) => sp
                .name
                .strip_prefix("space")
                .and_then(|n| n.parse::<u32>().ok()),
        };
        match (parsed, space) {
            (Some((class, index)), Some(space)) => {
                self.module.registers.push((
                    slot,
                    dxr_abi::Register {
                        class,
                        index,
                        space,
                    },
                ));
            }
            _ => self.error(
                Diagnostic::error(
                    "E0244",
                    r.span,
                    "malformed register: expected `register(t0)` or `register(u1, space2)`",
                )
                .with_label("not a register"),
            ),
        }
    }

    fn define_global(&mut self, ident: &ast::Ident, g: GlobalName) {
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

    fn declare_global(&mut self, v: &'a ast::VarDecl) {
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
                [Some(n)] => self.const_u32(n).filter(|n| (1..=4096).contains(n)),
                [None] if matches!(ty, ir::Type::Resource(_)) => {
                    let n = self
                        .array_sizes
                        .get(&self.qualify(&d.name.name))
                        .or_else(|| self.array_sizes.get(&d.name.name))
                        .copied()
                        .unwrap_or(0);
                    if n > 65536 {
                        self.error(
                            Diagnostic::error(
                                "E0211",
                                d.span,
                                format!(
                                    "`{}` is given {n} descriptors; at most 65536 are supported",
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

    fn declare_implicit_globals(&mut self) {
        let members = std::mem::take(&mut self.implicit_globals);
        if !members.is_empty() {
            self.add_cbuffer("$Globals".to_string(), members);
        }
    }

    fn declare_function(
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
                ty = ir::Type::Array(Box::new(ty), n);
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
                self.error(
                    Diagnostic::error(
                        "E0202",
                        p.ty.span,
                        "resources can be parameters of functions only, not of entry points or methods",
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
        // A prototype: the definition that follows provides the body.
        f.body.as_ref()?;
        let id = ir::FuncId(self.module.functions.len() as u32);
        let qname = self.qualify(&f.name.name);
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
        if this.is_none() {
            self.declare_entry(id, f, ok);
        }
        Some(id)
    }

    fn declare_entry(&mut self, id: ir::FuncId, f: &ast::FunctionDecl, sig_ok: bool) {
        let numthreads = f.attrs.iter().find(|a| a.name.name == "numthreads");
        let Some(attr) = f.attrs.iter().find(|a| a.name.name == "shader") else {
            // A compute shader compiled on its own (`-T cs_6_x`) has no `[shader]` attribute.
            if let Some(nt) = numthreads {
                self.declare_compute_entry(id, f, nt, sig_ok);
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
        if sig_ok {
            check::check_entry_signature(self, id, f, stage);
        }
        self.module.entries.push(ir::EntryPoint {
            name: f.name.name.clone(),
            stage,
            func: id,
            numthreads: [1, 1, 1],
            compute_inputs: Vec::new(),
        });
    }

    /// A `[numthreads(x, y, z)]` entry: the group size within D3D12's limits, and parameters
    /// that each carry a compute system value.
    fn declare_compute_entry(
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
                compute_inputs,
            });
        }
    }

    fn missing_const_init(&mut self, d: &ast::Declarator) {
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

    /// How many binding slots the module has (all declared before any body is lowered).
    pub(crate) fn binding_slots(&self) -> u32 {
        self.next_slot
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
    fn row_major(&self, modifiers: &[(ast::Modifier, Span)]) -> bool {
        let has = |m: ast::Modifier| modifiers.iter().any(|(x, _)| *x == m);
        has(ast::Modifier::RowMajor) || (self.pack_row_major && !has(ast::Modifier::ColumnMajor))
    }

    /// Looks up a module-scope name, reporting "cannot find" with a suggestion.
    fn unknown_name(&mut self, ident: &ast::Ident, visible: Vec<String>) {
        let mut candidates = visible;
        candidates.extend(self.globals.keys().cloned());
        candidates.extend(self.functions.keys().cloned());
        candidates.sort();
        candidates.dedup();
        let hint = suggest(&ident.name, candidates.iter().map(|s| s.as_str()));
        self.error(
            Diagnostic::error(
                "E0200",
                ident.span,
                format!("cannot find `{}` in this scope", ident.name),
            )
            .with_label("not declared")
            .with_suggestion(hint),
        );
    }

    /// `static const float w[] = { … };`: the array type its initializer list sizes. The list is
    /// lowered once in a scratch function just to count its values (diagnostics come from the
    /// real initialization in `$static_init`).
    fn unsized_static(&mut self, base: &ir::Type, d: &ast::Declarator) -> Option<ir::Type> {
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

    /// Evaluates a constant integer expression (array sizes, enum values, template arguments).
    fn const_u32(&mut self, e: &ast::Expr) -> Option<u32> {
        let v = self.const_i64(e)?;
        if !(0..=u32::MAX as i64).contains(&v) {
            self.error(
                Diagnostic::error("E0209", e.span, format!("{v} is out of range here"))
                    .with_label("expected a non-negative 32-bit integer"),
            );
            return None;
        }
        Some(v as u32)
    }

    fn const_i64(&mut self, e: &ast::Expr) -> Option<i64> {
        let not_const = |s: &mut Self| {
            s.error(
                Diagnostic::error("E0209", e.span, "expected a constant integer")
                    .with_label("not a constant"),
            );
            None
        };
        match &e.kind {
            ast::ExprKind::Int(i) => Some(i.value as i64),
            ast::ExprKind::Bool(b) => Some(*b as i64),
            ast::ExprKind::Ident(id) if self.local_consts.contains_key(&id.name) => {
                self.local_consts.get(&id.name).copied()
            }
            ast::ExprKind::Ident(id) => match self.lookup_global(&id.name) {
                Some(GlobalName::Builtin(i)) => Some(dxr_abi::CONSTANTS[i as usize].1 as i64),
                Some(GlobalName::Enum(v)) => Some(v as i64),
                Some(GlobalName::Const(c)) => {
                    if self.expanding.contains(&c) {
                        return not_const(self);
                    }
                    let init = self.consts[c].init;
                    self.expanding.push(c);
                    let v = self.const_i64(init);
                    self.expanding.pop();
                    v
                }
                _ => not_const(self),
            },
            ast::ExprKind::Unary(op, a) => {
                let v = self.const_i64(a)?;
                match op {
                    ast::UnOp::Neg => Some(v.wrapping_neg()),
                    ast::UnOp::Plus => Some(v),
                    ast::UnOp::BitNot => Some(!v),
                    ast::UnOp::Not => Some((v == 0) as i64),
                    _ => not_const(self),
                }
            }
            ast::ExprKind::Binary(op, a, b) => {
                let (x, y) = (self.const_i64(a)?, self.const_i64(b)?);
                use ast::BinOp as B;
                Some(match op {
                    B::Add => x.wrapping_add(y),
                    B::Sub => x.wrapping_sub(y),
                    B::Mul => x.wrapping_mul(y),
                    B::Div if y != 0 => x / y,
                    B::Rem if y != 0 => x % y,
                    B::Shl => x.wrapping_shl(y as u32),
                    B::Shr => x.wrapping_shr(y as u32),
                    B::BitAnd => x & y,
                    B::BitOr => x | y,
                    B::BitXor => x ^ y,
                    _ => return not_const(self),
                })
            }
            ast::ExprKind::Cast(_, a) => self.const_i64(a),
            _ => not_const(self),
        }
    }
}

impl Sema<'_> {
    /// `groupshared T name[N];`: one copy per thread group, in the group's block.
    fn groupshared_global(&mut self, v: &ast::VarDecl, ty: &ir::Type) {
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

/// Where a bitfield's bits live: `width` bits from bit `shift` of struct field `storage` (a
/// hidden `uint`/`int` the packing added).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct BitField {
    pub storage: u32,
    pub shift: u32,
    pub width: u32,
    pub signed: bool,
}
