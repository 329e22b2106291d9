//! The C preprocessor HLSL uses (clang's, as in DXC), on logos tokens.
//!
//! Supported: `#include "…"` and `<…>` through an [`IncludeHandler`], object-like and
//! function-like macros with `#`, `##` and `__VA_ARGS__`, `#if`/`#ifdef`/`#ifndef`/`#elif`/
//! `#else`/`#endif` with `defined` and integer expressions, `#undef`, `#pragma once` (other
//! pragmas are ignored with a warning), `#error`, `#line` (recorded in the source map as
//! presumed locations; spans keep pointing at the real file), and `-D` definitions.
//!
//! Tokens produced by a macro expansion carry the span of the invocation, and each expansion is
//! recorded, so diagnostics can say "in expansion of macro X".

use crate::lexer::{lex_raw, Spanned};
use crate::{span, Tok};
use dxr_diag::{Diagnostic, FileId, SourceMap, Span};
use std::collections::{HashMap, HashSet};

/// Finds the text of included files. The compiler does no IO itself; the CLI passes one that
/// reads the file system.
pub trait IncludeHandler {
    /// Returns `(display name, text)` for `#include "path"` (`angled` false) or `<path>`, written
    /// in the file named `includer`; `Err` says why it cannot be found.
    fn include(
        &mut self,
        path: &str,
        angled: bool,
        includer: &str,
    ) -> Result<(String, String), String>;
}

/// An include handler that finds nothing.
pub struct NoIncludes;

impl IncludeHandler for NoIncludes {
    fn include(&mut self, path: &str, _: bool, _: &str) -> Result<(String, String), String> {
        Err(format!(
            "cannot open `{path}`: no include paths are configured"
        ))
    }
}

/// Preprocessor settings.
#[derive(Clone, Debug, Default)]
pub struct PreprocessOptions {
    /// `-D NAME=VALUE` definitions (`-D NAME` arrives as `NAME=1`; `-D NAME=` defines it
    /// empty, as in C).
    pub defines: Vec<(String, String)>,
}

/// One macro expansion, for diagnostics.
#[derive(Clone, Debug, PartialEq)]
pub struct Expansion {
    /// Where the macro was used (its name through the closing parenthesis).
    pub site: Span,
    /// The macro.
    pub name: String,
    /// Where it was defined (`None` for `-D` and predefined macros).
    pub definition: Option<Span>,
}

/// The preprocessor's output.
pub struct Preprocessed {
    /// Tokens for the parser.
    pub tokens: Vec<Spanned>,
    /// Problems found.
    pub diagnostics: Vec<Diagnostic>,
    /// Every macro expansion.
    pub expansions: Vec<Expansion>,
}

#[derive(Clone, Debug)]
struct PTok {
    tok: Tok,
    text: String,
    lo: usize,
    hi: usize,
    /// A macro name that must not be expanded again (C's "painted blue").
    blue: bool,
}

#[derive(Clone, Debug)]
struct Macro {
    params: Option<Vec<String>>,
    variadic: bool,
    body: Vec<PTok>,
    def: Option<Span>,
}

struct Cond {
    /// This branch is being emitted.
    active: bool,
    /// Some branch of this `#if` chain was taken.
    taken: bool,
    /// The enclosing region is active.
    parent: bool,
    /// Where the `#if` was, for "unterminated" errors.
    at: Span,
}

const MAX_INCLUDE_DEPTH: usize = 64;
/// Files included in one translation unit (an include bomb includes exponentially many).
const MAX_INCLUDES: usize = 4096;
/// Tokens macro expansion may produce in one translation unit (a macro bomb doubles them at
/// each level).
const MAX_EXPANSION_TOKENS: usize = 1 << 20;

struct Pp<'a> {
    sources: &'a mut SourceMap,
    handler: &'a mut dyn IncludeHandler,
    macros: HashMap<String, Macro>,
    once: HashSet<String>,
    diags: Vec<Diagnostic>,
    out: Vec<Spanned>,
    expansions: Vec<Expansion>,
    depth: usize,
    /// `#include`s processed, against [`MAX_INCLUDES`].
    includes: usize,
    /// The `#include` of the main file being processed (where limits inside it are reported).
    outer_include: Option<Span>,
    /// Tokens macro bodies have produced, against [`MAX_EXPANSION_TOKENS`]; past it, macros
    /// are no longer expanded (one error says so).
    expanded: usize,
}

/// Preprocesses `file` (already in `sources`); included files are added to `sources`.
pub fn preprocess(
    sources: &mut SourceMap,
    file: FileId,
    opts: &PreprocessOptions,
    handler: &mut dyn IncludeHandler,
) -> Preprocessed {
    let mut pp = Pp {
        sources,
        handler,
        macros: HashMap::new(),
        once: HashSet::new(),
        diags: Vec::new(),
        out: Vec::new(),
        expansions: Vec::new(),
        depth: 0,
        includes: 0,
        outer_include: None,
        expanded: 0,
    };
    let predefined = [
        ("__HLSL_VERSION", "2021"),
        ("__SHADER_TARGET_MAJOR", "6"),
        ("__SHADER_TARGET_MINOR", "3"),
    ];
    for (n, v) in predefined {
        pp.define_text(n, v);
    }
    for (n, v) in &opts.defines {
        pp.define_text(n, v);
    }
    pp.run_file(file);
    // Past a limit the output is truncated anyway; parsing it would only add errors.
    if pp.includes > MAX_INCLUDES || pp.expanded > MAX_EXPANSION_TOKENS {
        pp.out.clear();
        pp.expansions.clear();
    }
    Preprocessed {
        tokens: pp.out,
        diagnostics: pp.diags,
        expansions: pp.expansions,
    }
}

/// Replaces comments by spaces (keeping newlines and offsets) and joins `\`-continued lines.
fn clean(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'"' => {
                out.push(b[i]);
                i += 1;
                while i < b.len() && b[i] != b'"' && b[i] != b'\n' {
                    if b[i] == b'\\' && i + 1 < b.len() && b[i + 1] != b'\n' {
                        out.push(b[i]);
                        i += 1;
                    }
                    out.push(b[i]);
                    i += 1;
                }
                if i < b.len() && b[i] == b'"' {
                    out.push(b[i]);
                    i += 1;
                }
            }
            b'/' if b.get(i + 1) == Some(&b'/') => {
                while i < b.len() && b[i] != b'\n' {
                    // A line comment ends at the newline, unless it is continued.
                    if b[i] == b'\\' && b.get(i + 1) == Some(&b'\n') {
                        out.extend_from_slice(b"  ");
                        i += 2;
                        continue;
                    }
                    out.push(b' ');
                    i += 1;
                }
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                out.extend_from_slice(b"  ");
                i += 2;
                while i < b.len() && !(b[i] == b'*' && b.get(i + 1) == Some(&b'/')) {
                    out.push(if b[i] == b'\n' { b'\n' } else { b' ' });
                    i += 1;
                }
                if i < b.len() {
                    out.extend_from_slice(b"  ");
                    i += 2;
                }
            }
            b'\\' if b.get(i + 1) == Some(&b'\n') => {
                // Line continuation: the newline disappears (offsets stay).
                out.extend_from_slice(b"  ");
                i += 2;
            }
            b'\\' if b.get(i + 1) == Some(&b'\r') && b.get(i + 2) == Some(&b'\n') => {
                out.extend_from_slice(b"   ");
                i += 3;
            }
            c => {
                out.push(c);
                i += 1;
            }
        }
    }
    String::from_utf8(out).unwrap_or_default()
}

impl Pp<'_> {
    fn define_text(&mut self, name: &str, value: &str) {
        let mut d = Vec::new();
        let body = self.ptoks(FileId(u32::MAX), value, 0, &mut d);
        self.macros.insert(
            name.to_string(),
            Macro {
                params: None,
                variadic: false,
                body,
                def: None,
            },
        );
    }

    fn ptoks(
        &mut self,
        file: FileId,
        text: &str,
        base: usize,
        diags: &mut Vec<Diagnostic>,
    ) -> Vec<PTok> {
        lex_raw(file, text, base, diags)
            .into_iter()
            .map(|(lo, tok, hi)| {
                let s = (lo & 0xFFFF_FFFF) - base;
                let e = (hi & 0xFFFF_FFFF) - base;
                PTok {
                    tok,
                    text: text.get(s..e).unwrap_or("").to_string(),
                    lo,
                    hi,
                    blue: false,
                }
            })
            .collect()
    }

    fn active(conds: &[Cond]) -> bool {
        conds.last().is_none_or(|c| c.active)
    }

    fn run_file(&mut self, file: FileId) {
        let text = clean(self.sources.text(file));
        let mut conds: Vec<Cond> = Vec::new();
        let mut pending: Vec<PTok> = Vec::new();
        let mut offset = 0;
        for line in text.split_inclusive('\n') {
            let start = offset;
            offset += line.len();
            let trimmed = line.trim_start();
            if let Some(directive) = trimmed.strip_prefix('#') {
                let flushed = std::mem::take(&mut pending);
                self.emit(flushed);
                let dstart = start + (line.len() - trimmed.len()) + 1;
                self.directive(file, directive, dstart, &mut conds);
                continue;
            }
            if Self::active(&conds) {
                let mut d = Vec::new();
                let toks = self.ptoks(file, line, start, &mut d);
                self.diags.extend(d);
                pending.extend(toks);
            }
        }
        self.emit(pending);
        for c in conds {
            self.diags.push(
                Diagnostic::error("E0010", c.at, "unterminated conditional directive")
                    .with_label("this `#if` has no `#endif`"),
            );
        }
    }

    fn emit(&mut self, toks: Vec<PTok>) {
        let expanded = self.expand(toks, &mut Vec::new());
        self.out
            .extend(expanded.into_iter().map(|t| (t.lo, t.tok, t.hi)));
    }

    fn directive(&mut self, file: FileId, text: &str, base: usize, conds: &mut Vec<Cond>) {
        let body = text.trim_end_matches(['\n', '\r']);
        let word_start = body.len() - body.trim_start().len();
        let rest0 = body.trim_start();
        let word_len = rest0
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(rest0.len());
        let word = &rest0[..word_len];
        let arg_off = base + word_start + word_len;
        let args = &rest0[word_len..];
        let dspan = Span::new(file, base - 1, base + word_start + word_len);
        let active = Self::active(conds);
        match word {
            "if" | "ifdef" | "ifndef" => {
                let value = if !active {
                    false
                } else if word == "if" {
                    self.eval_if(file, args, arg_off, dspan)
                } else {
                    let name = args.trim();
                    let def = self.macros.contains_key(name);
                    if word == "ifdef" {
                        def
                    } else {
                        !def
                    }
                };
                conds.push(Cond {
                    active: active && value,
                    taken: value,
                    parent: active,
                    at: dspan,
                });
            }
            "elif" | "else" => {
                let Some(c) = conds.last_mut() else {
                    self.diags.push(
                        Diagnostic::error("E0010", dspan, format!("`#{word}` without `#if`"))
                            .with_label("no open `#if`"),
                    );
                    return;
                };
                if c.taken || !c.parent {
                    c.active = false;
                    return;
                }
                let parent = c.parent;
                let value = if word == "else" {
                    true
                } else {
                    self.eval_if(file, args, arg_off, dspan)
                };
                let c = conds.last_mut().expect("checked above");
                c.active = parent && value;
                c.taken |= value;
            }
            "endif" => {
                if conds.pop().is_none() {
                    self.diags.push(
                        Diagnostic::error("E0010", dspan, "`#endif` without `#if`")
                            .with_label("no open `#if`"),
                    );
                }
            }
            _ if !active => {}
            "define" => self.define(file, args, arg_off, dspan),
            "undef" => {
                self.macros.remove(args.trim());
            }
            "include" => {
                let lead = args.len() - args.trim_start().len();
                let arg = self.include_argument(file, args.trim(), arg_off + lead);
                self.include(file, &arg, dspan)
            }
            "pragma" => {
                let p = args.trim();
                let packing = p.strip_prefix("pack_matrix").map(|a| {
                    a.trim()
                        .trim_start_matches('(')
                        .trim_end_matches(')')
                        .trim()
                });
                if p == "once" {
                    self.once.insert(self.sources.name(file).to_string());
                } else if let Some(which) = packing {
                    // The default matrix packing of what follows: a token the parser sees.
                    match which {
                        "row_major" | "column_major" => self.out.push((
                            crate::loc(file, dspan.start as usize),
                            Tok::PackMatrix(which == "row_major"),
                            crate::loc(file, dspan.end as usize),
                        )),
                        _ => self.diags.push(
                            Diagnostic::error(
                                "E0012",
                                dspan,
                                format!("`#pragma pack_matrix({which})`: expected row_major or column_major"),
                            )
                            .with_label("malformed pragma"),
                        ),
                    }
                } else if !p.starts_with("warning") {
                    self.diags.push(
                        Diagnostic::warning("W0010", dspan, format!("`#pragma {p}` is ignored"))
                            .with_label("unknown pragma"),
                    );
                }
            }
            "error" => {
                self.diags.push(
                    Diagnostic::error("E0011", dspan, format!("#error {}", args.trim()))
                        .with_label("`#error` directive"),
                );
            }
            "line" => {
                // `#line N ["file"]`: the next line presents as line N (of "file").
                let a = args.trim();
                let (num, rest) = a.split_at(a.find(char::is_whitespace).unwrap_or(a.len()));
                let name = rest.trim();
                let name = (name.len() >= 2 && name.starts_with('"') && name.ends_with('"'))
                    .then(|| name[1..name.len() - 1].to_string());
                match num.parse::<u32>() {
                    Ok(n) if name.is_some() || rest.trim().is_empty() => {
                        let next = (base + text.len()) as u32;
                        self.sources.add_line_mark(file, next, n, name);
                    }
                    _ => self.diags.push(
                        Diagnostic::error("E0012", dspan, "malformed `#line`")
                            .with_label("expected `#line N` or `#line N \"file\"`"),
                    ),
                }
            }
            "" => {}
            other => {
                self.diags.push(
                    Diagnostic::error(
                        "E0012",
                        dspan,
                        format!("unknown preprocessor directive `#{other}`"),
                    )
                    .with_label("not a directive"),
                );
            }
        }
    }

    fn define(&mut self, file: FileId, args: &str, base: usize, dspan: Span) {
        let mut d = Vec::new();
        let toks = self.ptoks(file, args, base, &mut d);
        self.diags.extend(d);
        let Some(name_tok) = toks.first() else {
            self.diags.push(
                Diagnostic::error("E0013", dspan, "`#define` needs a name")
                    .with_label("no macro name"),
            );
            return;
        };
        let name = match &name_tok.tok {
            Tok::Ident(n) => n.clone(),
            _ => {
                self.diags.push(
                    Diagnostic::error(
                        "E0013",
                        span(name_tok.lo, name_tok.hi),
                        "a macro name must be an identifier",
                    )
                    .with_label("not an identifier"),
                );
                return;
            }
        };
        // A function-like macro has `(` directly after its name.
        let function_like = toks
            .get(1)
            .is_some_and(|t| t.tok == Tok::LParen && t.lo == name_tok.hi);
        let mut params = None;
        let mut variadic = false;
        let mut body_start = 1;
        if function_like {
            let mut ps = Vec::new();
            let mut i = 2;
            loop {
                match toks.get(i).map(|t| &t.tok) {
                    Some(Tok::RParen) => {
                        i += 1;
                        break;
                    }
                    Some(Tok::Ident(p)) => ps.push(p.clone()),
                    Some(Tok::Dot) => {
                        // `...`
                        variadic = true;
                        i += 2;
                    }
                    Some(Tok::Comma) => {}
                    _ => {
                        self.diags.push(
                            Diagnostic::error(
                                "E0013",
                                dspan,
                                format!("malformed parameter list of macro `{name}`"),
                            )
                            .with_label("expected `(name, …)`"),
                        );
                        return;
                    }
                }
                i += 1;
            }
            params = Some(ps);
            body_start = i;
        }
        let body = toks[body_start.min(toks.len())..].to_vec();
        let def = Some(span(name_tok.lo, name_tok.hi));
        self.macros.insert(
            name,
            Macro {
                params,
                variadic,
                body,
                def,
            },
        );
    }

    /// `#include MACRO`: a macro that expands to `"file"` or `<file>` (C's computed include);
    /// any other argument is taken as written.
    fn include_argument(&mut self, file: FileId, arg: &str, base: usize) -> String {
        if !arg.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
            return arg.to_string();
        }
        let mut d = Vec::new();
        let toks = self.ptoks(file, arg, base, &mut d);
        self.diags.extend(d);
        let expanded = self.expand(toks, &mut Vec::new());
        match expanded.as_slice() {
            [t] if matches!(&t.tok, Tok::Str(_)) => match &t.tok {
                Tok::Str(s) => format!("\"{s}\""),
                _ => unreachable!(),
            },
            [first, .., last] if first.tok == Tok::Lt && last.tok == Tok::Gt => {
                let inner: Vec<String> = expanded[1..expanded.len() - 1]
                    .iter()
                    .map(|t| match &t.tok {
                        Tok::Ident(n) | Tok::TypeName(n) => n.clone(),
                        other => crate::lexer::token_text(other).to_string(),
                    })
                    .collect();
                format!("<{}>", inner.concat())
            }
            _ => arg.to_string(),
        }
    }

    fn include(&mut self, file: FileId, arg: &str, dspan: Span) {
        let (path, angled) = if let Some(p) = arg.strip_prefix('"').and_then(|r| r.split_once('"'))
        {
            (p.0.to_string(), false)
        } else if let Some(p) = arg.strip_prefix('<').and_then(|r| r.split_once('>')) {
            (p.0.to_string(), true)
        } else {
            self.diags.push(
                Diagnostic::error("E0014", dspan, "`#include` expects \"file\" or <file>")
                    .with_label("malformed include"),
            );
            return;
        };
        self.includes += 1;
        if self.depth == 0 {
            self.outer_include = Some(dspan);
        }
        if self.includes == MAX_INCLUDES + 1 {
            let (name, at) = self.sources.presumed(dspan.file, dspan.start);
            self.diags.push(
                Diagnostic::error(
                    "E0014",
                    self.outer_include.unwrap_or(dspan),
                    format!("more than {MAX_INCLUDES} `#include`s in one translation unit"),
                )
                .with_label("through this include")
                .with_note(format!("the include past the limit is at {name}:{}", at.line))
                .with_note("headers that include each other more than once without `#pragma once` or a guard multiply"),
            );
        }
        if self.includes > MAX_INCLUDES {
            return;
        }
        if self.depth >= MAX_INCLUDE_DEPTH {
            self.diags.push(
                Diagnostic::error(
                    "E0014",
                    dspan,
                    format!("includes nested more than {MAX_INCLUDE_DEPTH} deep"),
                )
                .with_label("probably an include cycle without `#pragma once`"),
            );
            return;
        }
        let includer = self.sources.name(file).to_string();
        match self.handler.include(&path, angled, &includer) {
            Ok((name, text)) => {
                let written = path.replace('\\', "/");
                let found = name.replace('\\', "/");
                if !found.ends_with(&written) {
                    // The found file's last components, as many as the include names.
                    let n = written.split('/').filter(|c| !c.is_empty()).count();
                    let parts: Vec<&str> = found.split('/').filter(|c| !c.is_empty()).collect();
                    let on_disk = parts[parts.len().saturating_sub(n)..].join("/");
                    self.diags.push(
                        Diagnostic::warning(
                            "W0006",
                            dspan,
                            format!("`{path}` was found as `{on_disk}`: the spelling differs in case or separators"),
                        )
                        .with_label("included here")
                        .with_note("DXC on Windows accepts it; on a case-sensitive file system only this fallback finds it"),
                    );
                }
                if self.once.contains(&name) {
                    return;
                }
                let id = self.sources.add(name, text);
                self.depth += 1;
                self.run_file(id);
                self.depth -= 1;
            }
            Err(why) => {
                self.diags.push(
                    Diagnostic::error("E0014", dspan, format!("cannot include `{path}`: {why}"))
                        .with_label("included here"),
                );
            }
        }
    }

    /// Evaluates an `#if`/`#elif` condition.
    fn eval_if(&mut self, file: FileId, args: &str, base: usize, dspan: Span) -> bool {
        let mut d = Vec::new();
        let toks = self.ptoks(file, args, base, &mut d);
        self.diags.extend(d);
        // `defined X` and `defined(X)` are resolved before macro expansion.
        let mut resolved = Vec::new();
        let mut i = 0;
        while i < toks.len() {
            if let Tok::Ident(n) = &toks[i].tok {
                if n == "defined" {
                    let (name, skip) = match (
                        toks.get(i + 1).map(|t| &t.tok),
                        toks.get(i + 2).map(|t| &t.tok),
                    ) {
                        (Some(Tok::LParen), Some(Tok::Ident(x))) => (Some(x.clone()), 4),
                        (Some(Tok::Ident(x)), _) => (Some(x.clone()), 2),
                        _ => (None, 1),
                    };
                    let v = name.is_some_and(|x| self.macros.contains_key(&x));
                    let mut t = toks[i].clone();
                    t.tok = Tok::Int(crate::IntLit {
                        value: v as u64,
                        unsigned: false,
                        long: false,
                    });
                    resolved.push(t);
                    i += skip;
                    continue;
                }
            }
            resolved.push(toks[i].clone());
            i += 1;
        }
        let expanded = self.expand(resolved, &mut Vec::new());
        if expanded.is_empty() {
            // `#if X` after `-D X=`: DXC rejects a condition that expands to nothing.
            self.diags.push(
                Diagnostic::error("E0015", dspan, "`#if` with no expression")
                    .with_label("the condition is empty, or its macros expand to nothing"),
            );
            return false;
        }
        let mut p = CondParser {
            toks: &expanded,
            i: 0,
        };
        match p.ternary() {
            Some(v) if p.i == expanded.len() => v != 0,
            _ => {
                self.diags.push(
                    Diagnostic::error(
                        "E0015",
                        dspan,
                        "invalid expression in preprocessor condition",
                    )
                    .with_label("expected an integer expression"),
                );
                false
            }
        }
    }

    fn expand(&mut self, toks: Vec<PTok>, active: &mut Vec<String>) -> Vec<PTok> {
        let mut out = Vec::with_capacity(toks.len());
        let mut i = 0;
        while i < toks.len() {
            let t = &toks[i];
            let name = match &t.tok {
                Tok::Ident(n) if !t.blue => n.clone(),
                _ => {
                    out.push(t.clone());
                    i += 1;
                    continue;
                }
            };
            let Some(m) = self.macros.get(&name).cloned() else {
                // `__LINE__` and `__FILE__`: where the use is (through `#line` too).
                let sp = span(t.lo, t.hi);
                let tok = match name.as_str() {
                    "__LINE__" => Some(Tok::Int(crate::lexer::IntLit {
                        value: self.sources.presumed(sp.file, sp.start).1.line as u64,
                        unsigned: false,
                        long: false,
                    })),
                    "__FILE__" => Some(Tok::Str(self.sources.presumed(sp.file, sp.start).0)),
                    _ => None,
                };
                let mut t = t.clone();
                if let Some(tok) = tok {
                    t.tok = tok;
                }
                out.push(t);
                i += 1;
                continue;
            };
            if active.contains(&name) {
                let mut b = t.clone();
                b.blue = true;
                out.push(b);
                i += 1;
                continue;
            }
            let site_lo = t.lo;
            let (body, site_hi, next) = match &m.params {
                None => (m.body.clone(), t.hi, i + 1),
                Some(params) => {
                    if toks.get(i + 1).map(|t| &t.tok) != Some(&Tok::LParen) {
                        out.push(t.clone());
                        i += 1;
                        continue;
                    }
                    let Some((args, close)) = collect_args(&toks, i + 2) else {
                        self.diags.push(
                            Diagnostic::error(
                                "E0016",
                                span(t.lo, t.hi),
                                format!("unterminated call of macro `{name}`"),
                            )
                            .with_label("no closing `)`"),
                        );
                        return out;
                    };
                    let n_named = params.len();
                    let ok = if m.variadic {
                        args.len() >= n_named
                    } else {
                        args.len() == n_named
                            || (n_named == 0 && args.len() == 1 && args[0].is_empty())
                    };
                    if !ok {
                        self.diags.push(
                            Diagnostic::error(
                                "E0016",
                                span(t.lo, toks[close].hi),
                                format!(
                                    "macro `{name}` takes {n_named} argument{}, found {}",
                                    if n_named == 1 { "" } else { "s" },
                                    args.len()
                                ),
                            )
                            .with_label("wrong number of arguments"),
                        );
                        i = close + 1;
                        continue;
                    }
                    let body = self.substitute(&m, params, &args, active);
                    (body, toks[close].hi, close + 1)
                }
            };
            let site = span(site_lo, site_hi);
            self.expanded += body.len();
            if self.expanded > MAX_EXPANSION_TOKENS {
                if self.expanded - body.len() <= MAX_EXPANSION_TOKENS {
                    self.diags.push(
                        Diagnostic::error(
                            "E0018",
                            site,
                            format!(
                                "macro expansion produced more than {MAX_EXPANSION_TOKENS} tokens"
                            ),
                        )
                        .with_label(format!("expanding `{name}` here crossed the limit"))
                        .with_note("a macro that uses another one twice doubles at each level"),
                    );
                }
                // Past the limit nothing more is expanded; the error stands for it.
                return out;
            }
            self.expansions.push(Expansion {
                site,
                name: name.clone(),
                definition: m.def,
            });
            let placed: Vec<PTok> = body
                .into_iter()
                .map(|mut b| {
                    b.lo = site_lo;
                    b.hi = site_hi;
                    b
                })
                .collect();
            active.push(name);
            let expanded = self.expand(placed, active);
            active.pop();
            out.extend(expanded);
            i = next;
        }
        out
    }

    /// The body of a function-like macro with its arguments put in: `#p` stringizes, `a ## b`
    /// pastes, other uses get the fully expanded argument.
    fn substitute(
        &mut self,
        m: &Macro,
        params: &[String],
        args: &[Vec<PTok>],
        active: &mut Vec<String>,
    ) -> Vec<PTok> {
        let arg_of = |name: &str| -> Option<Vec<PTok>> {
            if name == "__VA_ARGS__" && m.variadic {
                let mut v = Vec::new();
                for (k, a) in args[params.len()..].iter().enumerate() {
                    if k > 0 {
                        v.push(PTok {
                            tok: Tok::Comma,
                            text: ",".into(),
                            lo: 0,
                            hi: 0,
                            blue: false,
                        });
                    }
                    v.extend(a.iter().cloned());
                }
                return Some(v);
            }
            params
                .iter()
                .position(|p| p == name)
                .map(|i| args.get(i).cloned().unwrap_or_default())
        };
        let mut out: Vec<PTok> = Vec::new();
        let body = &m.body;
        let mut i = 0;
        while i < body.len() {
            let t = &body[i];
            if t.tok == Tok::Hash {
                if let Some(Tok::Ident(p)) = body.get(i + 1).map(|t| &t.tok) {
                    if let Some(a) = arg_of(p) {
                        let text = a
                            .iter()
                            .map(|t| t.text.as_str())
                            .collect::<Vec<_>>()
                            .join(" ");
                        out.push(PTok {
                            tok: Tok::Str(text.clone()),
                            text: format!("\"{text}\""),
                            lo: t.lo,
                            hi: t.hi,
                            blue: false,
                        });
                        i += 2;
                        continue;
                    }
                }
            }
            if t.tok == Tok::HashHash {
                // Paste the previous output token with the next body token (or argument).
                let next = body.get(i + 1);
                let rhs: Vec<PTok> = match next.map(|n| &n.tok) {
                    Some(Tok::Ident(p)) => {
                        arg_of(p).unwrap_or_else(|| vec![next.cloned().expect("exists")])
                    }
                    Some(_) => vec![next.cloned().expect("exists")],
                    None => Vec::new(),
                };
                let lhs = out.pop();
                let mut rhs_iter = rhs.into_iter();
                let first = rhs_iter.next();
                let text = format!(
                    "{}{}",
                    lhs.as_ref().map(|t| t.text.as_str()).unwrap_or(""),
                    first.as_ref().map(|t| t.text.as_str()).unwrap_or("")
                );
                let mut d = Vec::new();
                let lexed = self.ptoks(FileId(u32::MAX), &text, 0, &mut d);
                if lexed.len() == 1 && d.is_empty() {
                    let mut p = lexed.into_iter().next().expect("one token");
                    p.lo = t.lo;
                    p.hi = t.hi;
                    out.push(p);
                } else if !text.is_empty() {
                    self.diags.push(
                        Diagnostic::error(
                            "E0017",
                            span(t.lo, t.hi),
                            format!("pasting forms `{text}`, which is not one token"),
                        )
                        .with_label("in this `##`"),
                    );
                }
                out.extend(rhs_iter);
                i += 2;
                continue;
            }
            if let Tok::Ident(p) = &t.tok {
                let next_is_paste = body.get(i + 1).is_some_and(|n| n.tok == Tok::HashHash);
                if let Some(a) = arg_of(p) {
                    if next_is_paste {
                        out.extend(a);
                    } else {
                        out.extend(self.expand(a, active));
                    }
                    i += 1;
                    continue;
                }
            }
            out.push(t.clone());
            i += 1;
        }
        out
    }
}

/// Splits macro arguments at top-level commas; returns them and the index of the closing `)`.
fn collect_args(toks: &[PTok], start: usize) -> Option<(Vec<Vec<PTok>>, usize)> {
    let mut args = vec![Vec::new()];
    let mut depth = 0;
    let mut i = start;
    while i < toks.len() {
        match toks[i].tok {
            Tok::LParen => depth += 1,
            Tok::RParen if depth == 0 => return Some((args, i)),
            Tok::RParen => depth -= 1,
            Tok::Comma if depth == 0 => {
                args.push(Vec::new());
                i += 1;
                continue;
            }
            _ => {}
        }
        args.last_mut().expect("non-empty").push(toks[i].clone());
        i += 1;
    }
    None
}

/// Integer expressions of `#if`: C precedence, unknown identifiers are 0.
struct CondParser<'a> {
    toks: &'a [PTok],
    i: usize,
}

impl CondParser<'_> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.i).map(|t| &t.tok)
    }

    fn eat(&mut self, t: &Tok) -> bool {
        if self.peek() == Some(t) {
            self.i += 1;
            true
        } else {
            false
        }
    }

    fn ternary(&mut self) -> Option<i64> {
        let c = self.binary(1)?;
        if self.eat(&Tok::Question) {
            let a = self.ternary()?;
            if !self.eat(&Tok::Colon) {
                return None;
            }
            let b = self.ternary()?;
            return Some(if c != 0 { a } else { b });
        }
        Some(c)
    }

    fn binary(&mut self, min: u8) -> Option<i64> {
        let mut lhs = self.unary()?;
        loop {
            let (prec, op) = match self.peek() {
                Some(Tok::OrOr) => (1, Tok::OrOr),
                Some(Tok::AndAnd) => (2, Tok::AndAnd),
                Some(Tok::Pipe) => (3, Tok::Pipe),
                Some(Tok::Caret) => (4, Tok::Caret),
                Some(Tok::Amp) => (5, Tok::Amp),
                Some(Tok::EqEq) => (6, Tok::EqEq),
                Some(Tok::NotEq) => (6, Tok::NotEq),
                Some(Tok::Lt) => (7, Tok::Lt),
                Some(Tok::Gt) => (7, Tok::Gt),
                Some(Tok::Le) => (7, Tok::Le),
                Some(Tok::Ge) => (7, Tok::Ge),
                Some(Tok::Shl) => (8, Tok::Shl),
                Some(Tok::Shr) => (8, Tok::Shr),
                Some(Tok::Plus) => (9, Tok::Plus),
                Some(Tok::Minus) => (9, Tok::Minus),
                Some(Tok::Star) => (10, Tok::Star),
                Some(Tok::Slash) => (10, Tok::Slash),
                Some(Tok::Percent) => (10, Tok::Percent),
                _ => return Some(lhs),
            };
            if prec < min {
                return Some(lhs);
            }
            self.i += 1;
            // Left-associative: the right operand binds tighter.
            let rhs = self.binary(prec + 1)?;
            lhs = match op {
                Tok::OrOr => ((lhs != 0) || (rhs != 0)) as i64,
                Tok::AndAnd => ((lhs != 0) && (rhs != 0)) as i64,
                Tok::Pipe => lhs | rhs,
                Tok::Caret => lhs ^ rhs,
                Tok::Amp => lhs & rhs,
                Tok::EqEq => (lhs == rhs) as i64,
                Tok::NotEq => (lhs != rhs) as i64,
                Tok::Lt => (lhs < rhs) as i64,
                Tok::Gt => (lhs > rhs) as i64,
                Tok::Le => (lhs <= rhs) as i64,
                Tok::Ge => (lhs >= rhs) as i64,
                Tok::Shl => lhs.wrapping_shl(rhs as u32),
                Tok::Shr => lhs.wrapping_shr(rhs as u32),
                Tok::Plus => lhs.wrapping_add(rhs),
                Tok::Minus => lhs.wrapping_sub(rhs),
                Tok::Star => lhs.wrapping_mul(rhs),
                Tok::Slash => {
                    if rhs == 0 {
                        return None;
                    }
                    lhs.wrapping_div(rhs)
                }
                _ => {
                    if rhs == 0 {
                        return None;
                    }
                    lhs.wrapping_rem(rhs)
                }
            };
        }
    }

    fn unary(&mut self) -> Option<i64> {
        match self.peek()?.clone() {
            Tok::Bang => {
                self.i += 1;
                Some((self.unary()? == 0) as i64)
            }
            Tok::Minus => {
                self.i += 1;
                Some(self.unary()?.wrapping_neg())
            }
            Tok::Plus => {
                self.i += 1;
                self.unary()
            }
            Tok::Tilde => {
                self.i += 1;
                Some(!self.unary()?)
            }
            Tok::LParen => {
                self.i += 1;
                let v = self.ternary()?;
                if !self.eat(&Tok::RParen) {
                    return None;
                }
                Some(v)
            }
            Tok::Int(i) => {
                self.i += 1;
                Some(i.value as i64)
            }
            Tok::True => {
                self.i += 1;
                Some(1)
            }
            Tok::False => {
                self.i += 1;
                Some(0)
            }
            Tok::Ident(_) | Tok::TypeName(_) => {
                self.i += 1;
                Some(0)
            }
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Map(Vec<(&'static str, &'static str)>);
    impl IncludeHandler for Map {
        fn include(&mut self, path: &str, _: bool, _: &str) -> Result<(String, String), String> {
            self.0
                .iter()
                .find(|(n, _)| *n == path)
                .map(|(n, t)| (n.to_string(), t.to_string()))
                .ok_or_else(|| "not found".to_string())
        }
    }

    fn pp(src: &str, inc: Vec<(&'static str, &'static str)>) -> (String, Vec<Diagnostic>) {
        let mut sm = SourceMap::new();
        let f = sm.add("main.hlsl", src);
        let r = preprocess(
            &mut sm,
            f,
            &PreprocessOptions {
                defines: vec![("FROM_CLI".into(), "7".into())],
            },
            &mut Map(inc),
        );
        let text = r
            .tokens
            .iter()
            .map(|(_, t, _)| match t {
                Tok::Ident(s) | Tok::TypeName(s) => s.clone(),
                Tok::Int(i) => i.value.to_string(),
                Tok::Str(s) => format!("\"{s}\""),
                other => crate::lexer::token_text(other).to_string(),
            })
            .collect::<Vec<_>>()
            .join(" ");
        (text, r.diagnostics)
    }

    #[test]
    fn macros_conditionals_and_includes() {
        let (t, d) = pp(
            "#include \"a.h\"\n#include \"a.h\"\n#define SQR(x) ((x) * (x))\n#define CAT(a, b) a ## b\n#define STR(x) #x\n#if defined(A_H) && FROM_CLI > 2\nint y = SQR(2) + CAT(fo, o) + A;\n#else\nint z;\n#endif\nSTR(hello world)\n",
            vec![("a.h", "#pragma once\n#define A_H\n#define A 3 // three\n")],
        );
        assert!(d.is_empty(), "{d:?}");
        assert_eq!(t, "int y = ( ( 2 ) * ( 2 ) ) + foo + 3 ; \"hello world\"");
    }

    #[test]
    fn variadic_and_recursion_guard() {
        let (t, d) = pp(
            "#define F(...) f(__VA_ARGS__)\n#define X X + 1\nF(1, 2) X\n",
            vec![],
        );
        assert!(d.is_empty(), "{d:?}");
        assert_eq!(t, "f ( 1 , 2 ) X + 1");
    }

    #[test]
    fn errors_are_reported() {
        let (_, d) = pp(
            "#if 1\n#error nope\n#endif\n#include \"missing.h\"\n#if 1\n",
            vec![],
        );
        let codes: Vec<&str> = d.iter().map(|d| d.code).collect();
        assert_eq!(codes, vec!["E0011", "E0014", "E0010"]);
    }
}
