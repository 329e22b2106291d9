//! The logos lexer and the token pre-pass that feeds lalrpop.
//!
//! The pre-pass does two things an LR(1) grammar cannot: it reclassifies identifiers that name
//! types (built-in type names and the file's own `struct`/`typedef` names) as [`Tok::TypeName`],
//! which makes casts, constructors and declarations unambiguous; and it splits `>>` into two `>`
//! inside template argument lists (`Texture2D<vector<float, 4>>`). Characters the lexer does not
//! know become [`Tok::Error`] plus a diagnostic, so the parser keeps going.

use dxr_diag::{Diagnostic, FileId};
use logos::Logos;
use std::collections::HashSet;
use std::fmt;

/// An integer literal with its suffix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IntLit {
    /// The value (wrapped to 64 bits).
    pub value: u64,
    /// `u`/`U` suffix.
    pub unsigned: bool,
    /// `l`/`L` suffix.
    pub long: bool,
}

/// A float literal with its suffix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloatLit {
    /// The value, parsed at double precision.
    pub value: f64,
    /// `f`, `h`, `l` or none.
    pub suffix: Option<char>,
}

fn int_lit(lex: &mut logos::Lexer<Tok>) -> Option<IntLit> {
    let s = lex.slice();
    let body = s.trim_end_matches(['u', 'U', 'l', 'L']);
    let suffix = &s[body.len()..];
    let value = if let Some(hex) = body.strip_prefix("0x").or_else(|| body.strip_prefix("0X")) {
        u64::from_str_radix(hex, 16).ok()?
    } else if body.len() > 1 && body.starts_with('0') {
        u64::from_str_radix(&body[1..], 8).ok()?
    } else {
        body.parse::<u64>().ok()?
    };
    Some(IntLit {
        value,
        unsigned: suffix.contains(['u', 'U']),
        long: suffix.contains(['l', 'L']),
    })
}

fn float_lit(lex: &mut logos::Lexer<Tok>) -> Option<FloatLit> {
    let s = lex.slice();
    let last = s.chars().last()?;
    let (body, suffix) = if "fFhHlL".contains(last) {
        (&s[..s.len() - 1], Some(last.to_ascii_lowercase()))
    } else {
        (s, None)
    };
    Some(FloatLit {
        value: body.parse::<f64>().ok()?,
        suffix,
    })
}

/// A hexadecimal float (`0x1.8p-3f`, C99): hex mantissa with an optional fraction, power of 2.
fn hex_float_lit(lex: &mut logos::Lexer<Tok>) -> Option<FloatLit> {
    let s = &lex.slice()[2..];
    let last = s.chars().last()?;
    let (s, suffix) = if "fFhHlL".contains(last) {
        (&s[..s.len() - 1], Some(last.to_ascii_lowercase()))
    } else {
        (s, None)
    };
    let (mantissa, exp) = s.split_once(['p', 'P'])?;
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let mut value = 0f64;
    for c in int.chars() {
        value = value * 16.0 + c.to_digit(16)? as f64;
    }
    let mut scale = 1.0 / 16.0;
    for c in frac.chars() {
        value += c.to_digit(16)? as f64 * scale;
        scale /= 16.0;
    }
    let exp: i32 = exp.parse().ok()?;
    Some(FloatLit {
        value: value * 2f64.powi(exp),
        suffix,
    })
}

/// The old D3D spellings of special values: `1.#INF` (infinity), `1.#QNAN`, `1.#IND` (NaN).
fn special_float_lit(lex: &mut logos::Lexer<Tok>) -> Option<FloatLit> {
    let value = if lex.slice().ends_with("#INF") {
        f64::INFINITY
    } else {
        f64::NAN
    };
    Some(FloatLit {
        value,
        suffix: None,
    })
}

/// A token. `TypeName` and `Error` are produced by the pre-pass, never by logos itself.
#[derive(Logos, Clone, Debug, PartialEq)]
#[logos(skip r"[ \t\r\n\f]+")]
#[logos(skip(r"//[^\n]*", allow_greedy = true))]
#[logos(skip r"/\*([^*]|\*+[^*/])*\*+/")]
#[allow(missing_docs)]
pub enum Tok {
    #[token("struct")]
    Struct,
    #[token("cbuffer")]
    CBuffer,
    #[token("typedef")]
    Typedef,
    #[token("register")]
    Register,
    #[token("packoffset")]
    PackOffset,
    #[token("if")]
    If,
    #[token("else")]
    Else,
    #[token("for")]
    For,
    #[token("while")]
    While,
    #[token("do")]
    Do,
    #[token("break")]
    Break,
    #[token("continue")]
    Continue,
    #[token("return")]
    Return,
    #[token("discard")]
    Discard,
    #[token("switch")]
    Switch,
    #[token("case")]
    Case,
    #[token("default")]
    Default,
    #[token("enum")]
    Enum,
    #[token("class")]
    Class,
    #[token("template")]
    Template,
    #[token("operator")]
    Operator,
    #[token("interface")]
    Interface,
    /// `#pragma pack_matrix(row_major)` (`true`) or `(column_major)`, placed by the
    /// preprocessor where the directive was.
    PackMatrix(bool),
    #[token("typename")]
    Typename,
    #[token("namespace")]
    Namespace,
    #[token("using")]
    Using,
    #[token("::")]
    ColonColon,
    #[token("true")]
    True,
    #[token("false")]
    False,
    #[token("static")]
    Static,
    #[token("const")]
    Const,
    #[token("uniform")]
    Uniform,
    #[token("precise")]
    Precise,
    #[token("globallycoherent")]
    GloballyCoherent,
    #[token("export")]
    Export,
    #[token("sizeof")]
    Sizeof,
    #[token("groupshared")]
    GroupShared,
    #[token("inline")]
    Inline,
    #[token("in")]
    In,
    #[token("out")]
    Out,
    #[token("inout")]
    InOut,
    #[token("row_major")]
    RowMajor,
    #[token("column_major")]
    ColumnMajor,

    #[regex("[A-Za-z_][A-Za-z0-9_]*", |lex| lex.slice().to_string())]
    Ident(String),
    TypeName(String),
    /// A `<` opening the template arguments of a method (`buf.Load<float4>(…)`); pre-pass only.
    MethodLt,
    #[regex("0[xX][0-9a-fA-F]+[uUlL]*", int_lit)]
    #[regex("[0-9]+[uUlL]*", int_lit)]
    Int(IntLit),
    #[regex(r"[0-9]+\.[0-9]*([eE][+-]?[0-9]+)?[fFhHlL]?", float_lit)]
    #[regex(r"\.[0-9]+([eE][+-]?[0-9]+)?[fFhHlL]?", float_lit)]
    #[regex(r"[0-9]+[eE][+-]?[0-9]+[fFhHlL]?", float_lit)]
    #[regex(
        r"0[xX][0-9a-fA-F]*(\.[0-9a-fA-F]*)?[pP][+-]?[0-9]+[fFhHlL]?",
        hex_float_lit
    )]
    #[regex(r"[0-9]+\.[0-9]*#(INF|IND|QNAN|SNAN)", special_float_lit)]
    Float(FloatLit),
    /// A literal with a swizzle (`0.xxx`, `1.rr`): split by [`lex_raw`] into the integer, `.`
    /// and the swizzle, so it never reaches the parser.
    #[regex(r"[0-9]+\.[xyzwrgba]{1,4}")]
    LiteralSwizzle,
    #[regex(r#""([^"\\\n]|\\.)*""#, |lex| { let s = lex.slice(); s[1..s.len() - 1].to_string() })]
    Str(String),

    #[token("(")]
    LParen,
    #[token(")")]
    RParen,
    #[token("[")]
    LBracket,
    #[token("]")]
    RBracket,
    #[token("{")]
    LBrace,
    #[token("}")]
    RBrace,
    #[token(";")]
    Semi,
    #[token(",")]
    Comma,
    #[token(".")]
    Dot,
    #[token(":")]
    Colon,
    #[token("?")]
    Question,
    #[token("=")]
    Assign,
    #[token("+=")]
    AddAssign,
    #[token("-=")]
    SubAssign,
    #[token("*=")]
    MulAssign,
    #[token("/=")]
    DivAssign,
    #[token("%=")]
    RemAssign,
    #[token("&=")]
    AndAssign,
    #[token("|=")]
    OrAssign,
    #[token("^=")]
    XorAssign,
    #[token("<<=")]
    ShlAssign,
    #[token(">>=")]
    ShrAssign,
    #[token("+")]
    Plus,
    #[token("-")]
    Minus,
    #[token("*")]
    Star,
    #[token("/")]
    Slash,
    #[token("%")]
    Percent,
    #[token("++")]
    PlusPlus,
    #[token("--")]
    MinusMinus,
    #[token("&")]
    Amp,
    #[token("|")]
    Pipe,
    #[token("^")]
    Caret,
    #[token("~")]
    Tilde,
    #[token("!")]
    Bang,
    #[token("&&")]
    AndAnd,
    #[token("||")]
    OrOr,
    #[token("==")]
    EqEq,
    #[token("!=")]
    NotEq,
    #[token("<")]
    Lt,
    #[token(">")]
    Gt,
    #[token("<=")]
    Le,
    #[token(">=")]
    Ge,
    #[token("<<")]
    Shl,
    #[token(">>")]
    Shr,
    #[token("#")]
    Hash,
    #[token("##")]
    HashHash,
    Error,
}

impl fmt::Display for Tok {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Tok::Ident(s) => write!(f, "identifier `{s}`"),
            Tok::TypeName(s) => write!(f, "type `{s}`"),
            Tok::Int(i) => write!(f, "integer `{}`", i.value),
            Tok::Float(x) => write!(f, "number `{}`", x.value),
            Tok::Str(s) => write!(f, "string \"{s}\""),
            Tok::Error => write!(f, "invalid character"),
            other => write!(f, "`{}`", token_text(other)),
        }
    }
}

/// The source spelling of a fixed token.
pub fn token_text(t: &Tok) -> &'static str {
    use Tok::*;
    match t {
        Struct => "struct",
        CBuffer => "cbuffer",
        Typedef => "typedef",
        Register => "register",
        PackOffset => "packoffset",
        If => "if",
        Else => "else",
        For => "for",
        While => "while",
        Do => "do",
        Break => "break",
        Continue => "continue",
        Return => "return",
        Discard => "discard",
        Switch => "switch",
        Case => "case",
        Default => "default",
        Enum => "enum",
        Class => "class",
        Template => "template",
        Operator => "operator",
        Interface => "interface",
        PackMatrix(_) => "#pragma pack_matrix",
        Typename => "typename",
        Namespace => "namespace",
        Using => "using",
        ColonColon => "::",
        True => "true",
        False => "false",
        Static => "static",
        Const => "const",
        Uniform => "uniform",
        Precise => "precise",
        GloballyCoherent => "globallycoherent",
        Export => "export",
        Sizeof => "sizeof",
        GroupShared => "groupshared",
        Inline => "inline",
        In => "in",
        Out => "out",
        InOut => "inout",
        RowMajor => "row_major",
        ColumnMajor => "column_major",
        LParen => "(",
        RParen => ")",
        LBracket => "[",
        RBracket => "]",
        LBrace => "{",
        RBrace => "}",
        Semi => ";",
        Comma => ",",
        Dot => ".",
        Colon => ":",
        Question => "?",
        Assign => "=",
        AddAssign => "+=",
        SubAssign => "-=",
        MulAssign => "*=",
        DivAssign => "/=",
        RemAssign => "%=",
        AndAssign => "&=",
        OrAssign => "|=",
        XorAssign => "^=",
        ShlAssign => "<<=",
        ShrAssign => ">>=",
        Plus => "+",
        Minus => "-",
        Star => "*",
        Slash => "/",
        Percent => "%",
        PlusPlus => "++",
        MinusMinus => "--",
        Amp => "&",
        Pipe => "|",
        Caret => "^",
        Tilde => "~",
        Bang => "!",
        AndAnd => "&&",
        OrOr => "||",
        EqEq => "==",
        NotEq => "!=",
        Lt => "<",
        Gt => ">",
        Le => "<=",
        Ge => ">=",
        Shl => "<<",
        Shr => ">>",
        Hash => "#",
        HashHash => "##",
        MethodLt => "<",
        Ident(_) | TypeName(_) | Int(_) | Float(_) | Str(_) | Error | LiteralSwizzle => "",
    }
}

/// The scalar type names HLSL knows.
pub const SCALAR_TYPES: &[&str] = &[
    "bool",
    "int",
    "uint",
    "dword",
    "half",
    "float",
    "double",
    "min16float",
    "min10float",
    "min16int",
    "min12int",
    "min16uint",
    "int16_t",
    "uint16_t",
    "int32_t",
    "uint32_t",
    "int64_t",
    "uint64_t",
    "float16_t",
    "float32_t",
    "float64_t",
];

/// Built-in type names that are not scalars, vectors or matrices.
pub const OBJECT_TYPES: &[&str] = &[
    "void",
    // DXC's enums of the ray-tracing constants (`RAY_FLAG f = RAY_FLAG_NONE;`): `uint`s.
    "RAY_FLAG",
    "COMMITTED_STATUS",
    "CANDIDATE_TYPE",
    "vector",
    "matrix",
    "RayDesc",
    "BuiltInTriangleIntersectionAttributes",
    "RaytracingAccelerationStructure",
    "RayQuery",
    // Shader execution reordering (SM 6.9); a file may declare its own `HitObject` before it.
    "HitObject",
    "dx::HitObject",
    "SamplerState",
    "SamplerComparisonState",
    "Texture1D",
    "Texture1DArray",
    "Texture2D",
    "Texture2DArray",
    "Texture3D",
    "TextureCube",
    "TextureCubeArray",
    "RWTexture1D",
    "RWTexture1DArray",
    "RWTexture2D",
    "RWTexture2DArray",
    "RWTexture3D",
    "Buffer",
    "RWBuffer",
    "StructuredBuffer",
    "RWStructuredBuffer",
    "ByteAddressBuffer",
    "RWByteAddressBuffer",
    "ConstantBuffer",
    "AppendStructuredBuffer",
    "ConsumeStructuredBuffer",
    // Recognised so that they are reported as not supported (not as unknown types).
    "Texture2DMS",
    "Texture2DMSArray",
    "RasterizerOrderedTexture2D",
    "RasterizerOrderedBuffer",
];

/// Whether `name` is a built-in type name: a scalar, `scalarN`, `scalarRxC`, or an object type.
pub fn is_builtin_type(name: &str) -> bool {
    if OBJECT_TYPES.contains(&name) {
        return true;
    }
    SCALAR_TYPES.iter().any(|s| {
        name.strip_prefix(s).is_some_and(|rest| {
            let b = rest.as_bytes();
            let dim = |c: u8| (b'1'..=b'4').contains(&c);
            rest.is_empty()
                || (b.len() == 1 && dim(b[0]))
                || (b.len() == 3 && dim(b[0]) && b[1] == b'x' && dim(b[2]))
        })
    })
}

/// A token with its byte range, as lalrpop consumes it.
pub type Spanned = (usize, Tok, usize);

/// Lexes `text` and runs the pre-pass (no preprocessing).
pub fn lex(file: FileId, text: &str, diags: &mut Vec<Diagnostic>) -> Vec<Spanned> {
    prepass(lex_raw(file, text, 0, diags))
}

/// Lexes `text`, whose first byte is at offset `base` of `file`. Locations are encoded with
/// [`crate::loc`]. Problems are pushed to `diags`.
pub fn lex_raw(file: FileId, text: &str, base: usize, diags: &mut Vec<Diagnostic>) -> Vec<Spanned> {
    let mut raw = Vec::new();
    let mut lexer = Tok::lexer(text);
    while let Some(r) = lexer.next() {
        let span = lexer.span();
        let (lo, hi) = (
            crate::loc(file, base + span.start),
            crate::loc(file, base + span.end),
        );
        match r {
            Ok(Tok::LiteralSwizzle) => {
                // `0.xxx`: the integer, then `.` and the swizzle as a member access.
                let slice = lexer.slice();
                let dot = slice.find('.').unwrap_or(0);
                let at = |o: usize| crate::loc(file, base + span.start + o);
                let value = slice[..dot].parse::<u64>().unwrap_or(0);
                let int = IntLit {
                    value,
                    unsigned: false,
                    long: false,
                };
                raw.push((lo, Tok::Int(int), at(dot)));
                raw.push((at(dot), Tok::Dot, at(dot + 1)));
                raw.push((at(dot + 1), Tok::Ident(slice[dot + 1..].to_string()), hi));
            }
            Ok(t) => raw.push((lo, t, hi)),
            Err(()) => {
                let slice = lexer.slice();
                let msg = if slice.starts_with('"') {
                    "unterminated string literal".to_string()
                } else if slice.chars().next().is_some_and(|c| c.is_ascii_digit()) {
                    format!("invalid number literal `{slice}`")
                } else {
                    format!("unexpected character `{slice}`")
                };
                diags.push(
                    Diagnostic::error("E0001", crate::span(lo, hi), msg)
                        .with_label("the lexer does not know this"),
                );
                raw.push((lo, Tok::Error, hi));
            }
        }
    }
    raw
}

/// Names the file itself declares as types (`struct X`, `typedef … X;`).
/// `A :: B :: c` becomes one identifier `A::B::c` (and a leading `::x` is `x`): name lookup
/// through namespaces happens in sema.
fn merge_qualified(raw: Vec<Spanned>) -> Vec<Spanned> {
    let mut out: Vec<Spanned> = Vec::with_capacity(raw.len());
    let mut it = raw.into_iter().peekable();
    while let Some((l, t, r)) = it.next() {
        if t == Tok::ColonColon {
            if let Some((_, Tok::Ident(prev), pr)) = out.last_mut() {
                if let Some((_, Tok::Ident(_), _)) = it.peek() {
                    let Some((_, Tok::Ident(next), nr)) = it.next() else {
                        unreachable!()
                    };
                    prev.push_str("::");
                    prev.push_str(&next);
                    *pr = nr;
                    continue;
                }
            } else if let Some((_, Tok::Ident(_), _)) = it.peek() {
                // A leading `::` names the global namespace.
                continue;
            }
        }
        out.push((l, t, r));
    }
    out
}

fn user_type_names(toks: &[Spanned]) -> HashSet<String> {
    let mut names = HashSet::new();
    for (i, (_, t, _)) in toks.iter().enumerate() {
        match t {
            // `class X` outside `enum class` declares a struct type (or names a template
            // parameter, which is a type too).
            Tok::Struct | Tok::Class | Tok::Interface => {
                // `struct [raypayload] P`: the name follows the attribute.
                let mut j = i + 1;
                if matches!(toks.get(j), Some((_, Tok::LBracket, _))) {
                    while let Some((_, t, _)) = toks.get(j) {
                        j += 1;
                        if matches!(t, Tok::RBracket) {
                            break;
                        }
                    }
                }
                if let Some((_, Tok::Ident(n), _)) = toks.get(j) {
                    names.insert(n.clone());
                }
            }
            // `template <typename T, class U>`: the parameters name types in what follows.
            Tok::Template => {
                let mut j = i + 1;
                while let Some((_, t, _)) = toks.get(j) {
                    match t {
                        Tok::Typename | Tok::Class => {
                            if let Some((_, Tok::Ident(n), _)) = toks.get(j + 1) {
                                names.insert(n.clone());
                            }
                        }
                        Tok::Gt | Tok::LBrace | Tok::Semi => break,
                        _ => {}
                    }
                    j += 1;
                }
            }
            Tok::Enum => {
                let next = match toks.get(i + 1) {
                    Some((_, Tok::Class, _)) => toks.get(i + 2),
                    other => other,
                };
                if let Some((_, Tok::Ident(n), _)) = next {
                    names.insert(n.clone());
                }
            }
            Tok::Using => {
                if let (Some((_, Tok::Ident(n), _)), Some((_, Tok::Assign, _))) =
                    (toks.get(i + 1), toks.get(i + 2))
                {
                    names.insert(n.clone());
                }
            }
            Tok::Typedef => {
                // The declared name is the last identifier before the `;` (outside the body
                // of a `typedef struct { … } Name;`).
                let mut j = i + 1;
                let mut last = None;
                let mut depth = 0usize;
                while let Some((_, t, _)) = toks.get(j) {
                    match t {
                        Tok::LBrace => depth += 1,
                        Tok::RBrace => depth = depth.saturating_sub(1),
                        Tok::Semi if depth == 0 => break,
                        Tok::Ident(n) if depth == 0 => last = Some(n.clone()),
                        _ => {}
                    }
                    j += 1;
                }
                if let Some(n) = last {
                    names.insert(n);
                }
            }
            _ => {}
        }
    }
    names
}

/// Names of functions declared after `template <…>`: `name<T>(…)` calls them with arguments.
fn template_function_names(toks: &[Spanned]) -> HashSet<String> {
    let mut names = HashSet::new();
    for (i, (_, t, _)) in toks.iter().enumerate() {
        if !matches!(t, Tok::Template) {
            continue;
        }
        // The function's name is the identifier right before the first `(` after the header.
        let mut j = i + 1;
        while let Some((_, t, _)) = toks.get(j) {
            match t {
                Tok::LParen => {
                    if let Some((_, Tok::Ident(n), _)) = toks.get(j - 1) {
                        names.insert(n.clone());
                    }
                    break;
                }
                Tok::LBrace | Tok::Semi => break,
                _ => {}
            }
            j += 1;
        }
    }
    names
}

/// `#pragma pack_matrix` inside a struct or function body (engines switch packing around one
/// member). The grammar takes the pragma between declarations only; its meaning is kept: in a
/// struct body, each member after it gets the packing as a modifier (unless it has its own),
/// and the packing in force at the body's end applies after the declaration, as the pragma
/// does from where it stands to the end of the file.
fn relocate_pack_matrix(raw: Vec<Spanned>) -> Vec<Spanned> {
    if !raw.iter().any(|t| matches!(t.1, Tok::PackMatrix(_))) {
        return raw;
    }
    // Per open brace: whether it opened a struct body, and the packing set inside it.
    let mut stack: Vec<(bool, Option<bool>)> = Vec::new();
    // The packing to announce at file scope once the current top-level declaration ends.
    let mut pending: Option<bool> = None;
    let mut out: Vec<Spanned> = Vec::with_capacity(raw.len());
    let mut member_start = false;
    for (i, t) in raw.iter().enumerate() {
        match &t.1 {
            Tok::PackMatrix(rm) if !stack.is_empty() => {
                if let Some(top) = stack.last_mut() {
                    top.1 = Some(*rm);
                }
                pending = Some(*rm);
                continue;
            }
            Tok::LBrace => {
                // `struct Name [: Base] {`
                let is_struct = out
                    .iter()
                    .rev()
                    .take_while(|t| !matches!(t.1, Tok::Semi | Tok::LBrace | Tok::RBrace))
                    .any(|t| matches!(t.1, Tok::Struct | Tok::CBuffer));
                let inherited = stack.last().and_then(|s| s.1);
                stack.push((is_struct, if is_struct { inherited } else { None }));
                out.push(t.clone());
                member_start = is_struct;
                continue;
            }
            Tok::RBrace => {
                stack.pop();
                out.push(t.clone());
                member_start = stack.last().is_some_and(|s| s.0);
                // At file scope again: after `}` (a function) or `};` (a struct).
                if stack.is_empty() {
                    if let Some(rm) = pending {
                        let next_is_semi = matches!(raw.get(i + 1), Some((_, Tok::Semi, _)));
                        if !next_is_semi {
                            out.push((t.2, Tok::PackMatrix(rm), t.2));
                            pending = None;
                        }
                    }
                }
                continue;
            }
            Tok::Semi => {
                out.push(t.clone());
                if stack.is_empty() {
                    if let Some(rm) = pending.take() {
                        out.push((t.2, Tok::PackMatrix(rm), t.2));
                    }
                }
                member_start = stack.last().is_some_and(|s| s.0);
                continue;
            }
            _ => {}
        }
        if member_start {
            member_start = false;
            let explicit = matches!(t.1, Tok::RowMajor | Tok::ColumnMajor | Tok::Struct);
            if let (Some((true, Some(rm))), false) = (stack.last(), explicit) {
                let m = if *rm { Tok::RowMajor } else { Tok::ColumnMajor };
                out.push((t.0, m, t.0));
            }
        }
        out.push(t.clone());
    }
    out
}

/// C's spellings of the 32-bit integers: `unsigned int` (and a lone `unsigned`) is `uint`,
/// `signed int` is `int`, as DXC takes them.
fn c_integer_types(raw: Vec<Spanned>) -> Vec<Spanned> {
    let mut out: Vec<Spanned> = Vec::with_capacity(raw.len());
    let mut it = raw.into_iter().peekable();
    while let Some((l, t, r)) = it.next() {
        let spelled = match &t {
            Tok::Ident(n) if n == "unsigned" => Some("uint"),
            Tok::Ident(n) if n == "signed" => Some("int"),
            _ => None,
        };
        let Some(ty) = spelled else {
            out.push((l, t, r));
            continue;
        };
        let mut end = r;
        if let Some((_, Tok::Ident(n), nr)) = it.peek() {
            if n == "int" {
                end = *nr;
                it.next();
            }
        }
        out.push((l, Tok::Ident(ty.to_string()), end));
    }
    out
}

/// Drops the interpolation modifiers (`nointerpolation`, `centroid`, `linear`, `noperspective`,
/// `sample`) before a type: they shape pixel-shader inputs, which no stage here has. They are
/// contextual keywords, so a variable named `linear` stays an identifier.
fn drop_interpolation_modifiers(raw: Vec<Spanned>) -> Vec<Spanned> {
    const MODIFIERS: &[&str] = &[
        "nointerpolation",
        "centroid",
        "linear",
        "noperspective",
        "sample",
    ];
    let mut out: Vec<Spanned> = Vec::with_capacity(raw.len());
    for (i, t) in raw.iter().enumerate() {
        if let Tok::Ident(n) = &t.1 {
            let before_type = match raw.get(i + 1) {
                Some((_, Tok::Ident(next), _)) => {
                    is_builtin_type(next) || MODIFIERS.contains(&next.as_str())
                }
                _ => false,
            };
            if MODIFIERS.contains(&n.as_str()) && before_type {
                continue;
            }
        }
        out.push(t.clone());
    }
    out
}

/// Drops `[[vk::…]]` attributes (SPIR-V bindings, locations, push constants): they mean
/// nothing to DXR, and engines put them on globals, struct members, parameters and constant
/// buffers alike.
fn drop_vk_attributes(raw: Vec<Spanned>) -> Vec<Spanned> {
    let mut out = Vec::with_capacity(raw.len());
    let mut i = 0;
    while i < raw.len() {
        let opens = matches!(raw[i].1, Tok::LBracket)
            && matches!(raw.get(i + 1), Some((_, Tok::LBracket, _)))
            && matches!(raw.get(i + 2), Some((_, Tok::Ident(n), _)) if n.starts_with("vk::"));
        if !opens {
            out.push(raw[i].clone());
            i += 1;
            continue;
        }
        // Skip to the bracket that closes the outer `[`.
        let mut depth = 0usize;
        while i < raw.len() {
            match raw[i].1 {
                Tok::LBracket => depth += 1,
                Tok::RBracket => depth -= 1,
                _ => {}
            }
            i += 1;
            if depth == 0 {
                break;
            }
        }
    }
    out
}

/// Whether the tokens after a method name's `<` are template arguments of a call: names,
/// integers, commas, `::` and nested `<…>` up to the `>` that closes them, then `(`. Looks at
/// most 64 tokens ahead (template arguments are short).
fn closes_template_call(rest: &[Spanned]) -> bool {
    let mut depth = 1i32;
    for (i, (_, t, _)) in rest.iter().enumerate().take(64) {
        match t {
            Tok::Ident(_) | Tok::TypeName(_) | Tok::Int(_) | Tok::Comma => {}
            Tok::Lt => depth += 1,
            Tok::Gt | Tok::Shr => {
                depth -= if matches!(t, Tok::Shr) { 2 } else { 1 };
                if depth <= 0 {
                    return depth == 0 && matches!(rest.get(i + 1), Some((_, Tok::LParen, _)));
                }
            }
            _ => return false,
        }
    }
    false
}

/// Reclassifies type names and splits `>>` in template argument lists (see the module docs).
pub fn prepass(raw: Vec<Spanned>) -> Vec<Spanned> {
    let raw = merge_qualified(raw);
    let user = user_type_names(&raw);
    let template_fns = template_function_names(&raw);
    let mut out: Vec<Spanned> = Vec::with_capacity(raw.len());
    // Open template argument lists: a `<` directly after a type name opens one.
    let mut depth = 0usize;
    let is_type = |n: &str| {
        is_builtin_type(n)
            || user.contains(n)
            || n.rsplit("::")
                .next()
                .is_some_and(|last| last != n && user.contains(last))
    };
    let raw = c_integer_types(raw);
    let raw = relocate_pack_matrix(drop_interpolation_modifiers(drop_vk_attributes(raw)));
    let mut it = raw.into_iter();
    while let Some((l, t, r)) = it.next() {
        match t {
            // `struct [raypayload] P`: the attribute only marks a payload type, which every
            // payload is here (payload access qualifiers are checked, then every payload is
            // copied whole): it is dropped.
            Tok::LBracket if matches!(out.last(), Some((_, Tok::Struct, _))) => {
                for (_, t, _) in it.by_ref() {
                    if matches!(t, Tok::RBracket) {
                        break;
                    }
                }
            }
            // Adjacent string literals are one string, as in C (root signatures are written so).
            Tok::Str(s) if matches!(out.last(), Some((_, Tok::Str(_), _))) => {
                if let Some((_, Tok::Str(prev), end)) = out.last_mut() {
                    prev.push_str(&s);
                    *end = r;
                }
            }
            // `RWTexture2D<unorm float4>`: the format qualifiers say how a GPU stores texels;
            // texels here are 32-bit floats, so they are dropped.
            Tok::Ident(n)
                if (n == "unorm" || n == "snorm")
                    && matches!(it.as_slice().first(), Some((_, Tok::Ident(t), _)) if is_type(t)) =>
                {}
            Tok::Ident(n) if is_type(&n) => {
                // A member or variable may be named like a type (`Vertex Vertex;`, then
                // `hit.Vertex.Position` and, inside a method, `Vertex.Normal`): a name after
                // `.` or before `.`, or right after a type name and before what ends a
                // declarator, is an identifier.
                let next = it.as_slice().first().map(|(_, t, _)| t);
                let member =
                    matches!(out.last(), Some((_, Tok::Dot, _))) || matches!(next, Some(Tok::Dot));
                let declarator = matches!(out.last(), Some((_, Tok::TypeName(_), _)))
                    && matches!(
                        next,
                        Some(
                            Tok::Semi
                                | Tok::Comma
                                | Tok::Assign
                                | Tok::LBracket
                                | Tok::RParen
                                | Tok::Colon
                        )
                    );
                // `struct X` keeps X an identifier: the declaration names it.
                if member
                    || declarator
                    || matches!(
                        out.last(),
                        Some((_, Tok::Struct | Tok::Enum | Tok::Class | Tok::Interface, _))
                    )
                {
                    out.push((l, Tok::Ident(n), r));
                } else {
                    out.push((l, Tok::TypeName(n), r));
                }
            }
            Tok::Lt if matches!(out.last(), Some((_, Tok::TypeName(_), _))) => {
                depth += 1;
                out.push((l, t, r));
            }
            // `. name <` or `template_function <` followed by a type: template arguments.
            Tok::Lt
                if match out.last() {
                    // A template function's name is never compared, so `<` always opens.
                    Some((_, Tok::Ident(f), _)) if template_fns.contains(f) => true,
                    // `buf.Load<float4>(…)`, but not `v.zy < float2(…)`: the arguments must
                    // close with `>` and a call.
                    Some((_, Tok::Ident(_), _)) => {
                        out.len() >= 2
                            && matches!(out[out.len() - 2], (_, Tok::Dot, _))
                            && matches!(it.as_slice().first(), Some((_, Tok::Ident(n), _)) if is_type(n))
                            && closes_template_call(it.as_slice())
                    }
                    _ => false,
                } =>
            {
                depth += 1;
                out.push((l, Tok::MethodLt, r));
            }
            Tok::Gt if depth > 0 => {
                depth -= 1;
                out.push((l, t, r));
            }
            Tok::Shr if depth >= 2 => {
                depth -= 2;
                out.push((l, Tok::Gt, l + 1));
                out.push((l + 1, Tok::Gt, r));
            }
            Tok::Semi | Tok::LBrace | Tok::RBrace => {
                depth = 0;
                out.push((l, t, r));
            }
            _ => out.push((l, t, r)),
        }
    }
    out
}

/// A construct of another HLSL dialect in a token stream (before [`prepass`]): the first one,
/// as (start, end, what it is, the dialect and what to do). dxr-run compiles the HLSL DXC
/// compiles to DXIL; Slang and DXC's SPIR-V-only extensions are named rather than left to a
/// syntax error.
pub fn foreign_dialect(raw: &[Spanned]) -> Option<(usize, usize, String, &'static str)> {
    const SLANG: &str = "Slang, not HLSL: compile it to HLSL first (`slangc -target hlsl`)";
    const SPIRV: &str =
        "HLSL for SPIR-V only (`dxc -spirv`): DXIL and ray tracing on D3D12 have no such construct";
    for (i, (lo, t, hi)) in raw.iter().enumerate() {
        let Tok::Ident(n) = t else { continue };
        let next = |k: usize| raw.get(i + k).map(|t| &t.1);
        match n.as_str() {
            "__import" | "__exported" | "__generic" | "__target_switch" | "__intrinsic_asm"
            | "spirv_asm" => return Some((*lo, *hi, format!("`{n}`"), SLANG)),
            // `import module;` at the start of a declaration.
            "import"
                if matches!(next(1), Some(Tok::Ident(_)))
                    && matches!(next(2), Some(Tok::Semi | Tok::Dot))
                    && (i == 0 || matches!(raw[i - 1].1, Tok::Semi | Tok::RBrace)) =>
            {
                return Some((*lo, *hi, "`import`".into(), SLANG))
            }
            "vk" if matches!(next(1), Some(Tok::ColonColon)) => {
                if let Some((_, Tok::Ident(m), mhi)) = raw.get(i + 2) {
                    let spirv_only = m.starts_with("RawBuffer")
                        || m.starts_with("ext_")
                        || m == "SpirvType"
                        || m == "SpirvOpaqueType";
                    if spirv_only {
                        return Some((*lo, *mhi, format!("`vk::{m}`"), SPIRV));
                    }
                }
            }
            _ => {}
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(src: &str) -> Vec<Tok> {
        let mut d = Vec::new();
        let v = lex(FileId(0), src, &mut d);
        assert!(d.is_empty(), "{d:?}");
        v.into_iter().map(|(_, t, _)| t).collect()
    }

    #[test]
    fn type_names_and_literals() {
        let t = kinds("struct P { float3 c; }; P p; uint x = 0x10u; float f = 1e+38f; // c\n");
        assert_eq!(t[1], Tok::Ident("P".into()));
        assert_eq!(t[3], Tok::TypeName("float3".into()));
        assert_eq!(t[8], Tok::TypeName("P".into()));
        assert!(t.contains(&Tok::Int(IntLit {
            value: 16,
            unsigned: true,
            long: false
        })));
        assert!(t.contains(&Tok::Float(FloatLit {
            value: 1e38,
            suffix: Some('f')
        })));
    }

    #[test]
    fn splits_nested_template_close() {
        let t = kinds("Texture2D<vector<float, 4>> t; uint a = b >> 2;");
        assert_eq!(t.iter().filter(|t| **t == Tok::Gt).count(), 2);
        assert_eq!(t.iter().filter(|t| **t == Tok::Shr).count(), 1);
    }

    #[test]
    fn builtin_type_names() {
        for n in [
            "float",
            "float4",
            "uint2",
            "float3x4",
            "min16float2",
            "RWTexture2D",
        ] {
            assert!(is_builtin_type(n), "{n}");
        }
        for n in ["float5", "float4x", "RWTexture", "wsCamW"] {
            assert!(!is_builtin_type(n), "{n}");
        }
    }
}
