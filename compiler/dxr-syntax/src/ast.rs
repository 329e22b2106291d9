//! The syntax tree: what the source says, with spans, before any name or type is resolved.

use dxr_diag::Span;

/// A name with its span.
#[derive(Clone, Debug, PartialEq)]
pub struct Ident {
    /// The text.
    pub name: String,
    /// Where.
    pub span: Span,
}

/// A parsed file.
#[derive(Clone, Debug, Default)]
pub struct File {
    /// Top-level declarations in source order.
    pub items: Vec<Item>,
}

/// A top-level declaration.
#[derive(Clone, Debug)]
pub enum Item {
    /// `struct S { … };`
    Struct(StructDecl),
    /// `cbuffer B : register(b0) { … };`
    CBuffer(CBufferDecl),
    /// A global variable, resource or constant.
    Var(VarDecl),
    /// A function, possibly an entry point.
    Function(FunctionDecl),
    /// `typedef T Name;` or `using Name = T;`
    Typedef(TypedefDecl),
    /// `namespace N { … }`
    Namespace(Ident, Vec<Item>, Span),
    /// `enum E { … };` or `enum class E { … };`
    Enum(EnumDecl),
    /// `interface I { float Area(); };`: method prototypes (fields are reported)
    Interface(StructDecl),
    /// `using namespace N;`
    UsingNamespace(Ident, Span),
    /// `template <typename T, uint N> …` before a function or struct
    Template(Vec<TemplateParam>, Box<Item>, Span),
    /// `#pragma pack_matrix(row_major)` (`true`) or `(column_major)`: the default packing of
    /// the matrices declared after it.
    PackMatrix(bool, Span),
    /// A recognised construct outside the subset (interfaces), to be reported.
    Unsupported(String, Span),
    /// What remained of a declaration after a syntax error.
    Error(Span),
}

/// `[name(args)]`
#[derive(Clone, Debug)]
pub struct Attribute {
    /// The attribute name.
    pub name: Ident,
    /// Its arguments.
    pub args: Vec<Expr>,
    /// The whole attribute.
    pub span: Span,
}

/// A written type: `float4`, `RWTexture2D<float4>`, `Payload`, `vector<float, 3>`.
#[derive(Clone, Debug)]
pub struct TypeRef {
    /// The type's name.
    pub name: Ident,
    /// Template arguments, if any.
    pub args: Vec<TemplateArg>,
    /// The whole type.
    pub span: Span,
}

/// One template parameter: `typename T` / `class T`, or a constant `uint N`.
#[derive(Clone, Debug)]
pub struct TemplateParam {
    /// The name.
    pub name: Ident,
    /// The type of a constant parameter; `None` for a type parameter.
    pub constant: Option<TypeRef>,
}

/// One template argument.
#[derive(Clone, Debug)]
pub enum TemplateArg {
    /// A type.
    Type(TypeRef),
    /// A constant expression.
    Expr(Expr),
}

/// `struct Name { fields };`
#[derive(Clone, Debug)]
pub struct StructDecl {
    /// The struct's name.
    pub name: Ident,
    /// `struct D : B, I`: the base struct and interfaces, in order.
    pub bases: Vec<Ident>,
    /// Its fields.
    pub fields: Vec<VarDecl>,
    /// Its member functions.
    pub methods: Vec<FunctionDecl>,
    /// Its member function templates (`template<typename T> T Get()`).
    pub method_templates: Vec<(Vec<TemplateParam>, FunctionDecl)>,
    /// Structs defined inside it (`struct Outer { struct Inner { … } inner; }`), named
    /// `Outer::Inner`.
    pub nested: Vec<StructDecl>,
    /// The whole declaration.
    pub span: Span,
}

/// `enum [class] Name { A, B = 2 };`
#[derive(Clone, Debug)]
pub struct EnumDecl {
    /// The enum's name.
    pub name: Ident,
    /// `enum class`: values are only reachable as `Name::Value`.
    pub scoped: bool,
    /// The enumerators with their explicit values.
    pub variants: Vec<(Ident, Option<Expr>)>,
    /// The whole declaration.
    pub span: Span,
}

/// One entry in a `switch` body.
#[derive(Clone, Debug)]
pub enum SwitchItem {
    /// `case value:`
    Case(Expr, Span),
    /// `default:`
    Default(Span),
    /// A statement.
    Stmt(Stmt),
}

/// `cbuffer Name : register(bN) { fields };`
#[derive(Clone, Debug)]
pub struct CBufferDecl {
    /// The buffer's name.
    pub name: Ident,
    /// The register, if written.
    pub register: Option<RegisterSpec>,
    /// Its members (globals in HLSL).
    pub fields: Vec<VarDecl>,
    /// The whole declaration.
    pub span: Span,
}

/// `typedef T Name;`
#[derive(Clone, Debug)]
pub struct TypedefDecl {
    /// The aliased type.
    pub ty: TypeRef,
    /// The new name.
    pub name: Ident,
    /// The whole declaration.
    pub span: Span,
}

/// `register(t0, space1)`
#[derive(Clone, Debug)]
pub struct RegisterSpec {
    /// `t0`
    pub slot: Ident,
    /// `space1`
    pub space: Option<Ident>,
    /// The whole clause.
    pub span: Span,
}

/// `packoffset(c1.y)`
#[derive(Clone, Debug)]
pub struct PackOffsetSpec {
    /// `c1`
    pub register: Ident,
    /// `y`
    pub component: Option<Ident>,
    /// The whole clause.
    pub span: Span,
}

/// What follows a declarator's name after `:`.
#[derive(Clone, Debug)]
pub enum Post {
    /// A semantic.
    Semantic(Ident),
    /// `register(…)`
    Register(RegisterSpec),
    /// `packoffset(…)`
    PackOffset(PackOffsetSpec),
    /// `: 4`, a bitfield width
    BitField(u64, Span),
    /// `: read(caller, …)` / `: write(…)`, a payload access qualifier
    Access(Ident, Vec<Ident>),
}

/// A storage or type modifier keyword.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Modifier {
    /// `static`
    Static,
    /// `const`
    Const,
    /// `uniform`
    Uniform,
    /// `precise`
    Precise,
    /// `groupshared` (rejected by sema until thread-group memory is simulated)
    GroupShared,
    /// `inline`
    Inline,
    /// `row_major`
    RowMajor,
    /// `column_major`
    ColumnMajor,
    /// `globallycoherent` (meaningless on the CPU: every access is coherent)
    GloballyCoherent,
    /// `export` on library functions (every function of a library is visible here)
    Export,
}

/// A variable declaration with one or more declarators: `static const float a = 1, b = 2;`
#[derive(Clone, Debug)]
pub struct VarDecl {
    /// Modifiers with their spans.
    pub modifiers: Vec<(Modifier, Span)>,
    /// The declared type.
    pub ty: TypeRef,
    /// The names.
    pub declarators: Vec<Declarator>,
    /// The whole declaration.
    pub span: Span,
}

/// One declared name.
#[derive(Clone, Debug)]
pub struct Declarator {
    /// The name.
    pub name: Ident,
    /// Array dimensions (`[4]`, `[]`).
    pub array: Vec<Option<Expr>>,
    /// `: SEMANTIC`
    pub semantic: Option<Ident>,
    /// `: register(…)`
    pub register: Option<RegisterSpec>,
    /// `: packoffset(c1.y)` (constant-buffer members)
    pub packoffset: Option<PackOffsetSpec>,
    /// `: 4`: a bitfield (HLSL 2021) of that many bits
    pub bitfield: Option<(u64, Span)>,
    /// Payload access qualifiers (`read(caller) : write(miss)`): checked, then payloads are
    /// copied whole ([policy] fact sheet §3).
    pub access: Vec<(Ident, Vec<Ident>)>,
    /// `= init`
    pub init: Option<Expr>,
    /// The declarator.
    pub span: Span,
}

/// A parameter's direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamDir {
    /// `in` (the default)
    In,
    /// `out`
    Out,
    /// `inout` or `in out`
    InOut,
}

/// A function parameter.
#[derive(Clone, Debug)]
pub struct Param {
    /// Direction.
    pub dir: ParamDir,
    /// Other modifiers (`const`, `uniform`).
    pub modifiers: Vec<(Modifier, Span)>,
    /// The type.
    pub ty: TypeRef,
    /// The name.
    pub name: Ident,
    /// Array dimensions (`float3 v[3]`).
    pub array: Vec<Option<Expr>>,
    /// `: SV_RayPayload` and similar.
    pub semantic: Option<Ident>,
    /// `= default`
    pub default: Option<Expr>,
    /// The whole parameter.
    pub span: Span,
}

/// A function definition or declaration.
#[derive(Clone, Debug)]
pub struct FunctionDecl {
    /// `[shader("miss")]` and others.
    pub attrs: Vec<Attribute>,
    /// Modifiers before the return type.
    pub modifiers: Vec<(Modifier, Span)>,
    /// The return type.
    pub ret: TypeRef,
    /// The name.
    pub name: Ident,
    /// The parameters.
    pub params: Vec<Param>,
    /// The body (`None` for a prototype).
    pub body: Option<Block>,
    /// The whole function.
    pub span: Span,
}

/// `{ stmts }`
#[derive(Clone, Debug)]
pub struct Block {
    /// The statements.
    pub stmts: Vec<Stmt>,
    /// From `{` to `}`.
    pub span: Span,
}

/// A statement.
#[derive(Clone, Debug)]
pub struct Stmt {
    /// What kind.
    pub kind: StmtKind,
    /// Where.
    pub span: Span,
}

/// The kinds of statement.
#[derive(Clone, Debug)]
pub enum StmtKind {
    /// `{ … }`
    Block(Block),
    /// A local declaration.
    Decl(VarDecl),
    /// A struct defined in a function body, and the variables declared with it.
    Struct(Box<StructDecl>, Option<VarDecl>),
    /// An expression statement.
    Expr(Expr),
    /// `if (c) a else b`
    If(Expr, Box<Stmt>, Option<Box<Stmt>>),
    /// `while (c) body`
    While(Expr, Box<Stmt>),
    /// `do body while (c);`
    DoWhile(Box<Stmt>, Expr),
    /// `for (init; cond; step) body`
    For(Option<Box<Stmt>>, Option<Expr>, Option<Expr>, Box<Stmt>),
    /// `switch (e) { case …: … }` (C fallthrough)
    Switch(Expr, Vec<SwitchItem>),
    /// `break;`
    Break,
    /// `continue;`
    Continue,
    /// `return e;`
    Return(Option<Expr>),
    /// `discard;`
    Discard,
    /// `;`
    Empty,
    /// What remained after a syntax error.
    Error,
}

/// An expression.
#[derive(Clone, Debug)]
pub struct Expr {
    /// What kind.
    pub kind: ExprKind,
    /// Where.
    pub span: Span,
}

/// Binary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Rem,
    Shl,
    Shr,
    BitAnd,
    BitOr,
    BitXor,
    LogAnd,
    LogOr,
    Eq,
    Ne,
    Lt,
    Gt,
    Le,
    Ge,
}

impl BinOp {
    /// The operator's spelling.
    pub fn symbol(self) -> &'static str {
        use BinOp::*;
        match self {
            Add => "+",
            Sub => "-",
            Mul => "*",
            Div => "/",
            Rem => "%",
            Shl => "<<",
            Shr => ">>",
            BitAnd => "&",
            BitOr => "|",
            BitXor => "^",
            LogAnd => "&&",
            LogOr => "||",
            Eq => "==",
            Ne => "!=",
            Lt => "<",
            Gt => ">",
            Le => "<=",
            Ge => ">=",
        }
    }
}

/// Unary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum UnOp {
    Neg,
    Plus,
    Not,
    BitNot,
    PreInc,
    PreDec,
    PostInc,
    PostDec,
}

/// The kinds of expression.
#[derive(Clone, Debug)]
pub enum ExprKind {
    /// A name.
    Ident(Ident),
    /// An integer literal.
    Int(crate::IntLit),
    /// A float literal.
    Float(crate::FloatLit),
    /// `true` / `false`
    Bool(bool),
    /// A string (attribute arguments only).
    Str(String),
    /// `op e`
    Unary(UnOp, Box<Expr>),
    /// `a op b`
    Binary(BinOp, Box<Expr>, Box<Expr>),
    /// `a = b`, `a += b`
    Assign(Option<BinOp>, Box<Expr>, Box<Expr>),
    /// `c ? a : b`
    Ternary(Box<Expr>, Box<Expr>, Box<Expr>),
    /// `f(args)` or `obj.method(args)`
    Call(Box<Expr>, Vec<Expr>),
    /// `float3(1, 2, 3)`
    Construct(TypeRef, Vec<Expr>),
    /// `(T)e`
    Cast(TypeRef, Box<Expr>),
    /// `e.name`
    Member(Box<Expr>, Ident),
    /// `e.name<T…>`: a method with template arguments, only as a callee (`buf.Load<float4>`)
    TemplateMember(Box<Expr>, Ident, Vec<TemplateArg>),
    /// `f<T…>`: a function template with explicit arguments, only as a callee
    TemplateName(Ident, Vec<TemplateArg>),
    /// `e[i]`
    Index(Box<Expr>, Box<Expr>),
    /// `{ a, b }`
    InitList(Vec<Expr>),
    /// `a, b`
    Comma(Box<Expr>, Box<Expr>),
    /// `sizeof(T)` (or `sizeof(variable)`)
    SizeOf(TypeRef),
    /// What remained after a syntax error.
    Error,
}

/// Builds a binary expression (used by the grammar).
pub fn bin(_file: dxr_diag::FileId, l: usize, r: usize, op: BinOp, a: Expr, b: Expr) -> Expr {
    Expr {
        kind: ExprKind::Binary(op, Box::new(a), Box::new(b)),
        span: crate::span(l, r),
    }
}

/// Builds a statement (used by the grammar).
pub fn stmt(_file: dxr_diag::FileId, l: usize, r: usize, kind: StmtKind) -> Stmt {
    Stmt {
        kind,
        span: crate::span(l, r),
    }
}

/// One member of a struct body.
#[derive(Clone, Debug)]
pub enum Member {
    /// A field declaration.
    Field(VarDecl),
    /// A method.
    Method(FunctionDecl),
    /// A member function template.
    MethodTemplate(Vec<TemplateParam>, FunctionDecl),
    /// A nested struct definition.
    Nested(StructDecl),
}

/// A struct, class or interface declaration from its members (fields and methods mixed).
pub fn struct_decl(
    name: Ident,
    bases: Vec<Ident>,
    members: Vec<Vec<Member>>,
    span: Span,
) -> StructDecl {
    let mut fields = Vec::new();
    let mut methods = Vec::new();
    let mut method_templates = Vec::new();
    let mut nested = Vec::new();
    for m in members.into_iter().flatten() {
        match m {
            Member::Field(f) => fields.push(f),
            Member::Method(f) => methods.push(f),
            Member::MethodTemplate(p, f) => method_templates.push((p, f)),
            Member::Nested(s) => nested.push(s),
        }
    }
    StructDecl {
        name,
        bases,
        fields,
        methods,
        method_templates,
        nested,
        span,
    }
}

/// `struct S { … } a, b;`: the declaration of variables of a struct defined in place.
pub fn struct_vars(s: &StructDecl, declarators: Vec<Declarator>, span: Span) -> VarDecl {
    VarDecl {
        modifiers: Vec::new(),
        ty: TypeRef {
            name: s.name.clone(),
            args: Vec::new(),
            span: s.name.span,
        },
        declarators,
        span,
    }
}
