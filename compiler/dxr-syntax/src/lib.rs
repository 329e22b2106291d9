//! HLSL text to syntax tree: the logos lexer, the type-name pre-pass and the lalrpop grammar.
//!
//! Parsing never fails: [`parse`] always returns a tree, with the syntax errors it recovered from
//! as diagnostics. This crate knows nothing of types, stages or the IR.

pub mod ast;
mod depth;
mod lexer;
mod preprocess;

pub use lexer::{
    foreign_dialect, is_builtin_type, FloatLit, IntLit, Tok, OBJECT_TYPES, SCALAR_TYPES,
};
pub use preprocess::{
    preprocess, Expansion, IncludeHandler, NoIncludes, PreprocessOptions, Preprocessed,
};

/// Token locations in this crate are (file, offset) pairs packed into one `usize`, so that
/// tokens from included files keep pointing at their own file.
pub fn loc(file: FileId, offset: usize) -> usize {
    ((file.0 as usize) << 32) | (offset & 0xFFFF_FFFF)
}

/// The span between two packed locations.
pub fn span(lo: usize, hi: usize) -> Span {
    let file = FileId((lo >> 32) as u32);
    Span::new(
        file,
        lo & 0xFFFF_FFFF,
        if hi >> 32 == lo >> 32 {
            hi & 0xFFFF_FFFF
        } else {
            lo & 0xFFFF_FFFF
        },
    )
}

use dxr_diag::{Diagnostic, FileId, Span};
use lalrpop_util::{lalrpop_mod, ErrorRecovery, ParseError};

lalrpop_mod!(
    #[allow(clippy::all, unused, missing_docs)]
    grammar
);

/// Parses one file. Every syntax error is reported; the tree holds `Error` nodes where the parser
/// had to skip input.
pub fn parse(file: FileId, text: &str) -> (ast::File, Vec<Diagnostic>) {
    let mut diags = Vec::new();
    let tokens = lexer::lex(file, text, &mut diags);
    let (tree, more) = parse_tokens(file, tokens);
    diags.extend(more);
    (tree, diags)
}

/// Parses preprocessed tokens (locations packed with [`loc`]).
pub fn parse_tokens(
    file: FileId,
    tokens: Vec<(usize, Tok, usize)>,
) -> (ast::File, Vec<Diagnostic>) {
    let mut diags = Vec::new();
    // Input nested past the limits is not parsed: every later pass recurses over the tree.
    if let Some(d) = depth::check(&tokens) {
        return (ast::File::default(), vec![d]);
    }
    let tokens = lexer::prepass(tokens);
    let mut recovered: Vec<ErrorRecovery<usize, Tok, ()>> = Vec::new();
    let result =
        grammar::FileParser::new().parse(file, &mut recovered, tokens.into_iter().map(Ok::<_, ()>));
    for r in recovered {
        if let Some(d) = syntax_error(r.error) {
            diags.push(d);
        }
    }
    let tree = match result {
        Ok(f) => f,
        Err(e) => {
            if let Some(d) = syntax_error(e) {
                diags.push(d);
            }
            ast::File::default()
        }
    };
    (tree, diags)
}

fn pretty_expected(expected: &[String]) -> String {
    let has = |t: &str| expected.iter().any(|e| e == t);
    if has("IDENT") && has("INT") && has("\"(\"") {
        return "expected an expression".to_string();
    }
    let names: Vec<String> = expected
        .iter()
        .map(|e| match e.as_str() {
            "IDENT" => "an identifier".to_string(),
            "TYPENAME" => "a type".to_string(),
            "INT" | "FLOAT" => "a number".to_string(),
            "STRING" => "a string".to_string(),
            "ERROR" => String::new(),
            other => format!("`{}`", other.trim_matches('"')),
        })
        .filter(|s| !s.is_empty())
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    match names.len() {
        0 => String::new(),
        1 => format!("expected {}", names[0]),
        2..=5 => format!(
            "expected {} or {}",
            names[..names.len() - 1].join(", "),
            names[names.len() - 1]
        ),
        _ => String::new(),
    }
}

fn syntax_error(e: ParseError<usize, Tok, ()>) -> Option<Diagnostic> {
    let (sp, found, expected) = match e {
        // The lexer already reported its own errors.
        ParseError::UnrecognizedToken {
            token: (_, Tok::Error, _),
            ..
        }
        | ParseError::User { .. } => return None,
        ParseError::UnrecognizedToken {
            token: (l, t, r),
            expected,
        } => (span(l, r), t.to_string(), expected),
        ParseError::UnrecognizedEof { location, expected } => (
            span(location, location),
            "end of file".to_string(),
            expected,
        ),
        ParseError::ExtraToken { token: (l, t, r) } => (span(l, r), t.to_string(), Vec::new()),
        ParseError::InvalidToken { location } => (
            span(location, location + 1),
            "invalid token".into(),
            Vec::new(),
        ),
    };
    let exp = pretty_expected(&expected);
    let message = if exp.is_empty() {
        format!("syntax error: unexpected {found}")
    } else {
        format!("syntax error: {exp}, found {found}")
    };
    Some(Diagnostic::error("E0002", sp, message).with_label("unexpected here"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_entry_points_and_cbuffers() {
        let src = r#"
            RWTexture2D<float4> outTex : register(u0);
            cbuffer RayGenData { float3 wsCamPos; float3 wsCamU, wsCamV, wsCamW; };
            struct P { float3 color; };
            [shader("miss")]
            void Miss(inout P p) { p.color = float3(0, 0, 1); }
            [shader("raygeneration")]
            void RG() {
                uint2 px = DispatchRaysIndex().xy;
                P p = { float3(0, 0, 0) };
                float2 c = (px + float2(0.5, 0.5)) / 3;
                outTex[px] = float4(p.color, 1.0f);
            }
        "#;
        let (f, d) = parse(FileId(0), src);
        assert!(d.is_empty(), "{d:?}");
        assert_eq!(f.items.len(), 5);
    }

    #[test]
    fn recovers_from_two_errors() {
        let src = "void f() { int a = ; int b = 1; float c = 2 +; }";
        let (_, d) = parse(FileId(0), src);
        assert_eq!(d.len(), 2, "{d:?}");
    }
}
