//! Source files, spans and diagnostics, and the one place where diagnostics are rendered.
//!
//! Every compiler phase reports problems as [`Diagnostic`] values with a stable code (documented in
//! `spec/diagnostics.md`); none of them prints. The CLI and the test harness render them through
//! [`SourceMap::render`], which produces `file:line:col`, the source line and carets.

use codespan_reporting::diagnostic as cs;
use codespan_reporting::files::{self, SimpleFiles};
use codespan_reporting::term;

/// Identifies one file in a [`SourceMap`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct FileId(pub u32);

/// A byte range in one file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Span {
    /// The file.
    pub file: FileId,
    /// First byte.
    pub start: u32,
    /// One past the last byte.
    pub end: u32,
}

impl Span {
    /// A span in `file` covering `start..end`.
    pub fn new(file: FileId, start: usize, end: usize) -> Span {
        Span {
            file,
            start: start as u32,
            end: end as u32,
        }
    }

    /// The smallest span covering both.
    pub fn to(self, other: Span) -> Span {
        Span {
            file: self.file,
            start: self.start.min(other.start),
            end: self.end.max(other.end),
        }
    }
}

/// How bad a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    /// A note attached to nothing else.
    Note,
    /// A warning: compilation goes on.
    Warning,
    /// An error: no code is produced.
    Error,
}

impl Severity {
    /// "error", "warning" or "note".
    pub fn as_str(self) -> &'static str {
        match self {
            Severity::Note => "note",
            Severity::Warning => "warning",
            Severity::Error => "error",
        }
    }
}

/// One problem found in the source.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// Error, warning or note.
    pub severity: Severity,
    /// The stable code, e.g. `E0201` (see `spec/diagnostics.md`).
    pub code: &'static str,
    /// One line saying what is wrong.
    pub message: String,
    /// Where.
    pub span: Span,
    /// The text under the primary carets (may be empty).
    pub label: String,
    /// Further places, with what they say.
    pub secondary: Vec<(Span, String)>,
    /// Notes printed after the snippet (`= note: …`).
    pub notes: Vec<String>,
}

impl Diagnostic {
    /// An error with `code` at `span`.
    pub fn error(code: &'static str, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Error,
            code,
            message: message.into(),
            span,
            label: String::new(),
            secondary: Vec::new(),
            notes: Vec::new(),
        }
    }

    /// A warning with `code` at `span`.
    pub fn warning(code: &'static str, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(code, span, message)
        }
    }

    /// Sets the primary label.
    pub fn with_label(mut self, label: impl Into<String>) -> Diagnostic {
        self.label = label.into();
        self
    }

    /// Adds a secondary label.
    pub fn with_secondary(mut self, span: Span, label: impl Into<String>) -> Diagnostic {
        self.secondary.push((span, label.into()));
        self
    }

    /// Adds a note.
    pub fn with_note(mut self, note: impl Into<String>) -> Diagnostic {
        self.notes.push(note.into());
        self
    }

    /// Adds `help: did you mean `x`?` when a suggestion exists.
    pub fn with_suggestion(mut self, suggestion: Option<String>) -> Diagnostic {
        if let Some(s) = suggestion {
            self.notes.push(format!("help: did you mean `{s}`?"));
        }
        self
    }

    /// Whether this is an error.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// The closest name in `candidates` to `name`, if one is close enough to be a likely typo.
///
/// Similarity is Jaro-Winkler on the lower-cased names (so `Builtin…` finds `BuiltIn…`); ties go
/// to the candidate whose differing letters are nearest in the alphabet, then to the candidate
/// that comes first: callers list likelier names (the file's own, then common built-ins) first.
pub fn suggest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<String> {
    let lower = name.to_ascii_lowercase();
    let letter_distance = |c: &str| -> u32 {
        if c.len() != name.len() {
            return u32::MAX;
        }
        c.bytes()
            .zip(name.bytes())
            .map(|(a, b)| {
                (a.to_ascii_lowercase() as i32 - b.to_ascii_lowercase() as i32).unsigned_abs()
            })
            .sum()
    };
    let mut best: Option<(f64, u32, usize, &str)> = None;
    for (order, c) in candidates.into_iter().enumerate() {
        if c == name {
            continue;
        }
        let score = strsim::jaro_winkler(&lower, &c.to_ascii_lowercase());
        if score < 0.85 {
            continue;
        }
        let dist = letter_distance(c);
        let better = match best {
            None => true,
            Some((bs, bd, bo, _)) => {
                score > bs + 1e-9 || ((score - bs).abs() <= 1e-9 && (dist, order) < (bd, bo))
            }
        };
        if better {
            best = Some((score, dist, order, c));
        }
    }
    best.map(|(_, _, _, c)| c.to_string())
}

/// The files of one compilation, with their names and text.
#[derive(Clone, Default)]
pub struct SourceMap {
    files: SimpleFiles<String, String>,
    count: u32,
    /// `#line` marks: file, first physical line (0-based) they apply to, the line number it
    /// presents as, and the file name it presents (if given).
    line_marks: Vec<(FileId, u32, u32, Option<String>)>,
}

/// A resolved position: 1-based line and column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LineCol {
    /// 1-based line.
    pub line: u32,
    /// 1-based column (in characters).
    pub column: u32,
}

impl SourceMap {
    /// An empty map.
    pub fn new() -> SourceMap {
        SourceMap::default()
    }

    /// Adds a file and returns its id.
    pub fn add(&mut self, name: impl Into<String>, text: impl Into<String>) -> FileId {
        let id = self.files.add(name.into(), text.into());
        self.count += 1;
        FileId(id as u32)
    }

    /// How many files there are.
    pub fn len(&self) -> usize {
        self.count as usize
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The text of `file`.
    pub fn text(&self, file: FileId) -> &str {
        self.files
            .get(file.0 as usize)
            .map(|f| f.source().as_str())
            .unwrap_or("")
    }

    /// The name of `file`.
    pub fn name(&self, file: FileId) -> &str {
        self.files
            .get(file.0 as usize)
            .map(|f| f.name().as_str())
            .unwrap_or("<unknown>")
    }

    /// Records `#line N ["name"]`: from the physical line holding `offset` on, lines present
    /// as N, N + 1, … of `name` (or of the name an earlier mark gave).
    pub fn add_line_mark(&mut self, file: FileId, offset: u32, line: u32, name: Option<String>) {
        use files::Files;
        let idx = self
            .files
            .line_index(file.0 as usize, offset as usize)
            .unwrap_or(0) as u32;
        self.line_marks.push((file, idx, line, name));
    }

    /// The presumed location of a byte offset: its file name and line as `#line` directives
    /// present them (the physical ones without any), and its column.
    pub fn presumed(&self, file: FileId, offset: u32) -> (String, LineCol) {
        let lc = self.line_col(file, offset);
        let physical = lc.line - 1;
        let mut name = self.name(file).to_string();
        let mut line = lc.line;
        for (f, at, n, nm) in &self.line_marks {
            if *f == file && *at <= physical {
                line = n + (physical - at);
                if let Some(nm) = nm {
                    name = nm.clone();
                }
            }
        }
        (
            name,
            LineCol {
                line,
                column: lc.column,
            },
        )
    }

    /// Line and column of a byte offset (physical: `#line` does not change them; see
    /// [`SourceMap::presumed`]).
    pub fn line_col(&self, file: FileId, offset: u32) -> LineCol {
        use files::Files;
        let idx = file.0 as usize;
        let line = self.files.line_index(idx, offset as usize).unwrap_or(0);
        let column = self
            .files
            .column_number(idx, line, offset as usize)
            .unwrap_or(1);
        LineCol {
            line: line as u32 + 1,
            column: column as u32,
        }
    }

    /// Renders one diagnostic clang-style: `file:line:col`, the source line and carets.
    pub fn render(&self, d: &Diagnostic) -> String {
        let sev = match d.severity {
            Severity::Error => cs::Severity::Error,
            Severity::Warning => cs::Severity::Warning,
            Severity::Note => cs::Severity::Note,
        };
        let mut labels = vec![cs::Label::primary(
            d.span.file.0 as usize,
            d.span.start as usize..d.span.end as usize,
        )
        .with_message(d.label.clone())];
        for (s, m) in &d.secondary {
            labels.push(
                cs::Label::secondary(s.file.0 as usize, s.start as usize..s.end as usize)
                    .with_message(m.clone()),
            );
        }
        let mut notes = d.notes.clone();
        let (pname, plc) = self.presumed(d.span.file, d.span.start);
        let real = self.line_col(d.span.file, d.span.start);
        if pname != self.name(d.span.file) || plc.line != real.line {
            // The snippet shows the real text; `#line` says where it claims to come from.
            notes.push(format!(
                "presumed location (#line): {pname}:{}:{}",
                plc.line, plc.column
            ));
        }
        let diag = cs::Diagnostic::new(sev)
            .with_code(d.code)
            .with_message(d.message.clone())
            .with_labels(labels)
            .with_notes(notes);
        let config = term::Config {
            start_context_lines: 0,
            end_context_lines: 0,
            ..term::Config::default()
        };
        term::emit_into_string(&config, &self.files, &diag)
            .unwrap_or_else(|e| format!("{}: {} (while rendering: {e})\n", d.code, d.message))
    }

    /// One line per diagnostic: `file:line:col: severity: message [code]`.
    pub fn render_short(&self, d: &Diagnostic) -> String {
        let (name, lc) = self.presumed(d.span.file, d.span.start);
        format!(
            "{}:{}:{}: {}: {} [{}]",
            name,
            lc.line,
            lc.column,
            d.severity.as_str(),
            d.message,
            d.code
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_close_names_only() {
        let c = ["wsCamPos", "wsCamU", "wsCamV", "wsCamW"];
        assert_eq!(suggest("wsCamZ", c).as_deref(), Some("wsCamW"));
        assert_eq!(suggest("totallyDifferent", c), None);
        assert_eq!(
            suggest(
                "BuiltinIntersectionAttribs",
                ["BuiltInTriangleIntersectionAttributes", "RayDesc"]
            )
            .as_deref(),
            Some("BuiltInTriangleIntersectionAttributes")
        );
    }

    #[test]
    fn renders_location_and_caret() {
        let mut sm = SourceMap::new();
        let f = sm.add("a.hlsl", "float x = y;\n");
        let d = Diagnostic::error("E0200", Span::new(f, 10, 11), "cannot find `y`");
        let out = sm.render(&d);
        assert!(out.contains("a.hlsl:1:11"), "{out}");
        assert!(out.contains('^'), "{out}");
        assert_eq!(
            sm.render_short(&d),
            "a.hlsl:1:11: error: cannot find `y` [E0200]"
        );
    }
}
