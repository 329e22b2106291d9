//! Name resolution, type checking and lowering from the syntax tree to the IR.
//!
//! [`lower`] works through the whole file even after errors: an expression that failed to type
//! becomes a poison value that silences follow-on errors, so every independent mistake is
//! reported once. It returns the module and every diagnostic; the module is only meant for code
//! generation when no diagnostic is an error.

mod call;
mod cbuffer;
mod check;
mod consts;
mod declare;
mod expr;
mod names;
mod stmt;
mod templates;
mod types;
mod uninit;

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
    /// The namespace it is declared in: its initializer's names resolve there.
    ns: String,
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

impl Signature<'_> {
    /// How many arguments a call must give: the parameters before the trailing defaults.
    fn required(&self) -> usize {
        self.defaults
            .iter()
            .rposition(|d| d.is_none())
            .map_or(0, |i| i + 1)
    }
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
        "HitObject",
        "dx::HitObject",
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
    /// See [`LowerOptions::library`].
    library: bool,
    /// See [`LowerOptions::sixteen_bit_types`].
    sixteen_bit_types: bool,
    /// [`LowerOptions::shader_model`].
    shader_model: Option<(u32, u32)>,
    /// The built-in `dx::HitObject` struct, registered when the file first names it (so
    /// files without it keep their IR).
    hit_object: Option<ir::StructId>,
    /// Whether a feature past the target's shader model was reported (once per file).
    reported_shader_model: bool,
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
    /// Member function templates by struct: (name, template).
    method_templates: HashMap<ir::StructId, Vec<(String, FnTemplate<'a>)>>,
    /// Instances of member function templates.
    method_instances: HashMap<(ir::StructId, String, Vec<TArg>), ir::FuncId>,
    /// Functions with resource parameters (instantiated per resource argument), by name.
    resource_fns: HashMap<String, Vec<FnTemplate<'a>>>,
    /// Methods with resource parameters by struct and name, instantiated per resource
    /// argument like [`Sema::resource_fns`].
    resource_methods: HashMap<(ir::StructId, String), Vec<FnTemplate<'a>>>,
    /// Their instances by name and resource arguments.
    /// Instances of functions with resource parameters: by name, the bound parameters and
    /// the parameters that take a binding held in memory.
    #[allow(clippy::type_complexity)]
    resource_instances: HashMap<(String, Vec<(String, ir::GlobalId)>, Vec<String>), ir::FuncId>,
    /// While declaring such an instance: its resource parameters' globals, by name.
    resource_params: Vec<(String, ir::GlobalId)>,
    /// The resource parameters of the instance being declared that take the binding a caller
    /// holds in memory (a local, a field, a run-time array element) instead of being bound.
    resource_value_params: HashSet<String>,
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
    /// Functions declared by a prototype whose definition has not been seen.
    prototypes: HashSet<ir::FuncId>,
    /// Locals declared without an initializer: (function, local, file, offset of the
    /// declaration), for W0007 (`uninit.rs`).
    uninit_decls: Vec<(u32, u32, u32, u32)>,
    signatures: Vec<Signature<'a>>,
    facts: Vec<FunctionFacts>,
    /// Where facts of the scratch function that sizes unsized arrays go (discarded).
    scratch_facts: FunctionFacts,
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
    /// A library target (`-T lib_6_x`): only `[shader("…")]` functions are entry points, as in
    /// DXC; otherwise a `[numthreads]` function without one is a compute entry too (a file
    /// compiled as a compute shader, `-T cs_6_x`).
    pub library: bool,
    /// DXC's `-enable-16bit-types`: `half` is then a 16-bit float (not run yet: E0211).
    pub sixteen_bit_types: bool,
    /// The target's shader model, `(6, minor)`: a feature of a later one (`dx::HitObject`
    /// needs 6.9) is an error that names the model it needs. `None`: the newest.
    pub shader_model: Option<(u32, u32)>,
}

/// Lowers a parsed file to IR.
pub fn lower(file: &ast::File) -> Lowered {
    lower_with(file, &LowerOptions::default())
}

/// Lowers a parsed file to IR with options.
pub fn lower_with(file: &ast::File, opts: &LowerOptions) -> Lowered {
    let mut s = Sema {
        array_sizes: opts.array_sizes.clone(),
        library: opts.library,
        sixteen_bit_types: opts.sixteen_bit_types,
        shader_model: opts.shader_model,
        hit_object: None,
        reported_shader_model: false,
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
        method_templates: HashMap::new(),
        method_instances: HashMap::new(),
        resource_fns: HashMap::new(),
        resource_methods: HashMap::new(),
        resource_instances: HashMap::new(),
        resource_params: Vec::new(),
        resource_value_params: HashSet::new(),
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
        prototypes: HashSet::new(),
        uninit_decls: Vec::new(),
        signatures: Vec::new(),
        facts: Vec::new(),
        scratch_facts: FunctionFacts::default(),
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
    check::undefined_prototypes(&mut s);
    Lowered {
        module: s.module,
        diagnostics: s.diags,
        facts: s.facts,
    }
}

impl<'a> Sema<'a> {
    /// The facts of the function being lowered (a sink for the scratch function that only
    /// sizes an unsized array's initializer).
    pub(crate) fn facts_of(&mut self, id: ir::FuncId) -> &mut FunctionFacts {
        if (id.0 as usize) < self.facts.len() {
            &mut self.facts[id.0 as usize]
        } else {
            &mut self.scratch_facts
        }
    }

    fn error(&mut self, d: Diagnostic) {
        self.diags.push(d);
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
