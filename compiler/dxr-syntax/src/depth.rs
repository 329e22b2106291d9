//! The nesting limits, checked on the tokens before parsing: the passes after the parser
//! (sema, the IR verifier, code generation, even dropping the tree) recurse over expressions and
//! statements, so input nested without bound would overflow the stack. Two bounds, each an
//! E0005 at the token that crosses it:
//! - brackets `( [ {` nested more than [`MAX_BRACKETS`] deep (clang's `-fbracket-depth`);
//! - more than [`MAX_NESTING`] levels of syntax tree: brackets plus, at each open bracket, the
//!   operators and statement keywords since its last `,` or `;` — a bound on the depth of the
//!   tree the parser would build (`a + a + … + a` is as deep as it is long, `{1, 2, …}` is flat).

use crate::lexer::Tok;
use dxr_diag::Diagnostic;

/// Bracket depth limit.
pub const MAX_BRACKETS: usize = 256;
/// Syntax-tree depth limit.
pub const MAX_NESTING: usize = 1024;

/// The first place the tokens cross a limit.
pub fn check(tokens: &[(usize, Tok, usize)]) -> Option<Diagnostic> {
    // Per open bracket (and the outermost level): operators since its last separator.
    let mut levels: Vec<usize> = vec![0];
    let mut ops = 0usize;
    for (lo, t, hi) in tokens {
        use Tok::*;
        match t {
            LParen | LBracket | LBrace => {
                levels.push(0);
                if levels.len() - 1 > MAX_BRACKETS {
                    return Some(
                        Diagnostic::error(
                            "E0005",
                            crate::span(*lo, *hi),
                            format!("brackets nested more than {MAX_BRACKETS} deep"),
                        )
                        .with_label("too deep")
                        .with_note("split it into named values or smaller functions"),
                    );
                }
            }
            RParen | RBracket | RBrace if levels.len() > 1 => {
                ops -= levels.pop().unwrap_or(0);
            }
            Comma | Semi => {
                let l = levels.last_mut().expect("the outermost level");
                ops -= *l;
                *l = 0;
            }
            Plus | Minus | Star | Slash | Percent | PlusPlus | MinusMinus | Amp | Pipe | Caret
            | Tilde | Bang | AndAnd | OrOr | EqEq | NotEq | Lt | Gt | Le | Ge | Shl | Shr
            | Question | Colon | Dot | Assign | AddAssign | SubAssign | MulAssign | DivAssign
            | RemAssign | AndAssign | OrAssign | XorAssign | ShlAssign | ShrAssign | If | Else
            | For | While | Do | Switch | Return => {
                *levels.last_mut().expect("the outermost level") += 1;
                ops += 1;
            }
            _ => {}
        }
        if ops + levels.len() > MAX_NESTING {
            return Some(
                Diagnostic::error(
                    "E0005",
                    crate::span(*lo, *hi),
                    format!("expression or statement nested more than {MAX_NESTING} levels deep"),
                )
                .with_label("too deep")
                .with_note(
                    "operators in one chain and nested blocks each add a level; split it into statements",
                ),
            );
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use dxr_diag::FileId;

    fn depth_error(src: &str) -> bool {
        let mut diags = Vec::new();
        let tokens = crate::lexer::lex(FileId(0), src, &mut diags);
        super::check(&tokens).is_some()
    }

    /// Flat lists and long code split into statements stay far below the limits; one chain or
    /// one nest past them does not.
    #[test]
    fn limits_count_depth_not_length() {
        let table: Vec<String> = (0..5000).map(|i| format!("{i}.5")).collect();
        assert!(!depth_error(&format!(
            "static const float t[5000] = {{ {} }};",
            table.join(", ")
        )));
        let stmts = "x = x * 2 + 1;\n".repeat(5000);
        assert!(!depth_error(&format!(
            "void f() {{ float x = 0; {stmts} }}"
        )));
        let args: Vec<&str> = vec!["a + b"; 3000];
        assert!(!depth_error(&format!(
            "void f() {{ g({}); }}",
            args.join(", ")
        )));
        assert!(depth_error(&format!(
            "float y = {};",
            vec!["x"; 1100].join(" + ")
        )));
        assert!(depth_error(&format!(
            "float y = {}x{};",
            "(".repeat(300),
            ")".repeat(300)
        )));
        assert!(!depth_error(&format!(
            "float y = {}x{};",
            "(".repeat(200),
            ")".repeat(200)
        )));
    }
}
