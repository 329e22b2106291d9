//! `printf`: the format checked against its arguments.

use super::*;

impl Sema<'_> {
    /// `printf("format", args…)`: the format is checked against the arguments here, each
    /// argument lane is widened to the 64-bit word the runtime formats.
    pub(super) fn printf(
        &mut self,
        cx: &mut FnCx,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        use dxr_abi::printf::{Conv, Piece};
        let bad = |s: &mut Self, at: Span, msg: String, label: &str| {
            s.error(Diagnostic::error("E0252", at, msg).with_label(label.to_string()));
        };
        let Some(first) = args.first() else {
            self.error(arity_error(name, 1, 0, span));
            return Val::Poison;
        };
        let pieces = match &first.kind {
            ast::ExprKind::Str(f) => {
                match unescape(f).and_then(|f| Ok((dxr_abi::printf::parse(&f)?, f))) {
                    Ok((p, f)) => Some((f, p)),
                    Err(e) => {
                        bad(
                            self,
                            first.span,
                            format!("bad `printf` format: {e}"),
                            "this format",
                        );
                        None
                    }
                }
            }
            _ => {
                bad(
                    self,
                    first.span,
                    "the first argument of `printf` must be a string literal".into(),
                    "not a string",
                );
                None
            }
        };
        let Some((format, pieces)) = pieces else {
            for a in &args[1..] {
                let _ = self.value(cx, a);
            }
            return Val::Poison;
        };
        let specs: Vec<_> = pieces
            .iter()
            .filter_map(|p| match p {
                Piece::Arg(s) => Some(s),
                Piece::Text(_) => None,
            })
            .collect();
        if specs.len() != args.len() - 1 {
            bad(
                self,
                span,
                format!(
                    "the `printf` format has {} conversion{} but {} argument{} follow{}",
                    specs.len(),
                    if specs.len() == 1 { "" } else { "s" },
                    args.len() - 1,
                    if args.len() == 2 { "" } else { "s" },
                    if args.len() == 2 { "s" } else { "" }
                ),
                "format and arguments disagree",
            );
            return Val::Poison;
        }
        let mut lanes = Vec::new();
        let mut ok = true;
        for (spec, a) in specs.into_iter().zip(&args[1..]) {
            let Some((v, ty)) = self.value(cx, a) else {
                ok = false;
                continue;
            };
            let (Some(n), Some(k)) = (ty.components(), ty.scalar_kind()) else {
                let t = self.type_str(&ty);
                bad(
                    self,
                    a.span,
                    format!("`printf` prints scalars and vectors, not `{t}`"),
                    "cannot be printed",
                );
                ok = false;
                continue;
            };
            if n as usize != spec.lanes {
                let hint = if n > 1 {
                    format!(" (use `%v{n}…`)")
                } else {
                    String::new()
                };
                bad(
                    self,
                    a.span,
                    format!(
                        "this conversion prints {} value{} but the argument has {n} component{}{hint}",
                        spec.lanes,
                        if spec.lanes == 1 { "" } else { "s" },
                        if n == 1 { "" } else { "s" }
                    ),
                    "wrong number of components",
                );
                ok = false;
                continue;
            }
            let float_arg = matches!(k, ScalarKind::Float | ScalarKind::Double);
            if spec.conv.integer() == float_arg {
                let t = self.type_str(&ty);
                let want = if float_arg { "an integer" } else { "a float" };
                bad(
                    self,
                    a.span,
                    format!("this conversion takes {want}, not `{t}` (convert it explicitly)"),
                    "wrong type for the conversion",
                );
                ok = false;
                continue;
            }
            let (wide, same_width) = match spec.conv {
                Conv::Float(_) => (ScalarKind::Double, None),
                // As C does: a 32-bit value is reinterpreted at its width, then widened.
                Conv::Signed => (ScalarKind::Int64, Some(ScalarKind::Int)),
                _ => (ScalarKind::Uint64, Some(ScalarKind::Uint)),
            };
            for i in 0..n {
                let mut lane = if n == 1 {
                    v
                } else {
                    // Expressions are trees: each lane reads its own copy of the vector.
                    let v = if i + 1 < n { cx.clone_expr(v) } else { v };
                    cx.push(ExprKind::Swizzle(v, vec![i]), Type::Scalar(k), a.span)
                };
                // Only 32-bit integers of the other signedness: `%u` of an int, `%d` of a uint.
                let flip = same_width
                    .filter(|w| *w != k && matches!(k, ScalarKind::Int | ScalarKind::Uint));
                if let Some(w) = flip {
                    lane = cx.push(ExprKind::Convert(lane), Type::Scalar(w), a.span);
                }
                lanes.push(cx.push(ExprKind::Convert(lane), Type::Scalar(wide), a.span));
            }
        }
        if !ok {
            return Val::Poison;
        }
        let index = match self.module.strings.iter().position(|s| *s == format) {
            Some(i) => i,
            None => {
                self.module.strings.push(format);
                self.module.strings.len() - 1
            }
        } as u32;
        cx.emit(
            ir::Stmt::Printf {
                format: index,
                args: lanes,
            },
            span,
        );
        Val::Void
    }
}

/// C's escapes in a string literal: `\n \t \r \0 \\ \" \' \a \b \f \v \xHH`.
pub(super) fn unescape(s: &str) -> Result<String, String> {
    let mut out = String::new();
    let mut it = s.chars();
    while let Some(c) = it.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        let e = it.next().ok_or("a `\\` ends the string")?;
        out.push(match e {
            'n' => '\n',
            't' => '\t',
            'r' => '\r',
            '0' => '\0',
            'a' => '\u{7}',
            'b' => '\u{8}',
            'f' => '\u{c}',
            'v' => '\u{b}',
            '\\' | '"' | '\'' | '?' => e,
            'x' => {
                let hex: String = it
                    .clone()
                    .take_while(|c| c.is_ascii_hexdigit())
                    .take(2)
                    .collect();
                for _ in 0..hex.len() {
                    it.next();
                }
                let v = u8::from_str_radix(&hex, 16).map_err(|_| "`\\x` needs hex digits")?;
                v as char
            }
            other => return Err(format!("unknown escape `\\{other}`")),
        });
    }
    Ok(out)
}
