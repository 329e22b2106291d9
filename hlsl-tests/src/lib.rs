//! The file-driven harness. Each `.hlsl` file under `hlsl-tests/` says what to do with it and
//! what must come out; the grammar is in `spec/testing.md`.
//!
//! - `//@ test: check` compiles the file; every diagnostic must be matched by an annotation
//!   under the offending line, and every annotation by a diagnostic.
//! - `//@ test: ir` compiles the file and snapshots its IR text (insta, in the test binary).
//! - `//@ test: run` renders (the file itself, or `//@ render: PATH`) and checks
//!   `//@ expect-pixel:` lines, or `//@ expect-run-error:`.
//!
//! Annotations: `//    ^^^^ error[E0200]: message` marks the columns of the line above (the
//! nearest line that is not an annotation). Carets stand at their own columns; an annotation
//! written `//^…` with no space marks from column 1. A following `//    = note text` line expects
//! that note on the same diagnostic.

use dxr_diag::{Diagnostic, SourceMap};
use std::path::{Path, PathBuf};

/// What a test file asks for.
#[derive(Clone, Debug, PartialEq)]
pub enum Kind {
    /// Diagnostics only.
    Check,
    /// IR snapshot.
    Ir,
    /// Render and check pixels.
    Run,
}

/// One expected diagnostic.
#[derive(Clone, Debug, PartialEq)]
pub struct Expected {
    /// 1-based line of the code the annotation points at.
    pub line: u32,
    /// 1-based first column.
    pub col: u32,
    /// Number of carets.
    pub len: u32,
    /// `error`, `warning` or `note`.
    pub severity: String,
    /// The code, e.g. `E0200`.
    pub code: String,
    /// The exact message.
    pub message: String,
    /// Notes that must be present.
    pub notes: Vec<String>,
    /// The annotation's own line, for failure messages.
    pub at: u32,
}

/// A pixel expectation: `//@ expect-pixel: x y = r g b a [~tol]`.
#[derive(Clone, Debug, PartialEq)]
pub struct PixelExpect {
    /// Column.
    pub x: u32,
    /// Row.
    pub y: u32,
    /// Expected components.
    pub value: Vec<f32>,
    /// Absolute tolerance per component.
    pub tol: f32,
}

/// A parsed test file.
#[derive(Clone, Debug)]
pub struct TestFile {
    /// The file.
    pub path: PathBuf,
    /// Its text.
    pub text: String,
    /// What to do.
    pub kind: Kind,
    /// Expected diagnostics.
    pub expected: Vec<Expected>,
    /// `//@ render: PATH` (relative to the test file).
    pub render: Option<PathBuf>,
    /// `//@ size: WxH`
    pub size: Option<(u32, u32)>,
    /// Pixel checks.
    pub pixels: Vec<PixelExpect>,
    /// `//@ expect-run-error: text` (a substring of the error).
    pub run_error: Option<String>,
    /// `//@ threads: N`
    pub threads: Option<usize>,
    /// `//@ expect-buffer: NAME = v v v [~tol]`: the words of a writable buffer after the run;
    /// repeated lines for one buffer continue its list (the last tolerance counts).
    pub buffers: Vec<(String, Vec<f64>, f64)>,
    /// `//@ dispatch: WxHxD`: run like `dxr-run render --dispatch` (empty scene unless the
    /// run block has one; thread groups for a compute shader).
    pub dispatch: Option<[u32; 3]>,
    /// `//@ buffer: NAME = COUNT`: like `--buffer NAME=COUNT`.
    pub buffer_counts: Vec<(String, u32)>,
    /// `//@ expect-print: [x, y, z] Entry: text`: the whole `printf` log, line by line, as
    /// `dxr-run render` prints it (also checked when the run fails as expected).
    pub prints: Vec<String>,
    /// `//@ printf-limit: N`
    pub print_limit: Option<usize>,
    /// `//@ printf-at: X,Y[,Z]`
    pub print_filter: Option<[u32; 3]>,
    /// `//@ trace: X,Y[,Z]`
    pub trace: Option<[u32; 3]>,
    /// `//@ loop-limit: N`
    pub loop_limit: Option<u64>,
    /// `//@ expect-counter: NAME = N`: a structured buffer's hidden counter after the run.
    pub counters: Vec<(String, u32)>,
    /// `//@ wave-size: N`
    pub wave_size: Option<u32>,
    /// `//@ expect-opaque-rays: N`: how many TraceRays took the opaque-triangle path
    /// (`spec/pipeline.md`, "Traversal paths").
    pub opaque_rays: Option<u64>,
    /// `//@ expect-heat: KIND x y = N` (or `> N`): a heatmap value at a pixel (`KIND` as for
    /// `--heatmap`); any such line renders with the per-thread counts on.
    pub heat: Vec<HeatCheck>,
    /// `//@ expect-reorders: N`: how many `dx::MaybeReorderThread` calls sorted their thread.
    pub reorders: Option<u64>,
    /// `//@ expect-omm: RESOLVED SAVED`: triangle candidates an opacity micromap decided, and
    /// of those the ones that would have run an any-hit shader without it.
    pub omm: Option<(u64, u64)>,
    /// `//@ reorder-visible: yes`: the case shows the order threads ran in (an atomic counter), so
    /// its run without reordering differs on purpose; otherwise a run that reorders must equal
    /// the same run without reordering bit for bit.
    pub reorder_visible: bool,
    /// `//@ expect-packet-rays: N`: how many rays were walked in 8-ray packets (where the CPU
    /// has AVX2; none elsewhere).
    pub packet_rays: Option<u64>,
}

/// A heatmap expectation (see [`TestFile::heat`]).
#[derive(Clone, Debug, PartialEq)]
pub struct HeatCheck {
    /// The kind, as `--heatmap` names it.
    pub kind: dxr_driver::HeatmapKind,
    /// The pixel.
    pub x: u32,
    /// The pixel.
    pub y: u32,
    /// `true`: the value must exceed `value`; else equal it.
    pub greater: bool,
    /// The value.
    pub value: f64,
}

fn parse_annotation(line: &str) -> Option<(u32, u32, String)> {
    let trimmed = line.trim_start();
    let indent = line.len() - trimmed.len();
    let rest = trimmed.strip_prefix("//")?;
    let (col, after) = if let Some(r) = rest.strip_prefix('^') {
        // `//^` marks from column 1.
        let _ = r;
        (1u32, rest)
    } else {
        let r2 = rest.trim_start();
        if !r2.starts_with('^') {
            return None;
        }
        let col = (indent + 2 + (rest.len() - r2.len())) as u32 + 1;
        (col, r2)
    };
    let carets = after.chars().take_while(|c| *c == '^').count() as u32;
    let text = after[carets as usize..].trim().to_string();
    Some((col, carets, text))
}

/// Parses directives and annotations.
pub fn parse_test(path: &Path, text: &str) -> Result<TestFile, String> {
    let mut kind = None;
    let mut expected: Vec<Expected> = Vec::new();
    let mut render = None;
    let mut size = None;
    let mut pixels = Vec::new();
    let mut run_error = None;
    let mut threads = None;
    let mut buffers: Vec<(String, Vec<f64>, f64)> = Vec::new();
    let mut dispatch = None;
    let mut buffer_counts = Vec::new();
    let mut prints = Vec::new();
    let mut print_limit = None;
    let mut print_filter = None;
    let mut trace = None;
    let mut loop_limit = None;
    let mut counters = Vec::new();
    let mut wave_size = None;
    let mut opaque_rays = None;
    let mut reorders = None;
    let mut omm = None;
    let mut reorder_visible = false;
    let mut packet_rays = None;
    let mut heat = Vec::new();
    let mut last_code_line = 0u32;
    for (i, line) in text.lines().enumerate() {
        let n = i as u32 + 1;
        let t = line.trim_start();
        if let Some(d) = t.strip_prefix("//@") {
            let (key, value) = d
                .split_once(':')
                .ok_or_else(|| format!("line {n}: directive without `:`"))?;
            let value = value.trim();
            match key.trim() {
                "test" => {
                    kind = Some(match value {
                        "check" => Kind::Check,
                        "ir" => Kind::Ir,
                        "run" => Kind::Run,
                        other => return Err(format!("line {n}: unknown test kind `{other}`")),
                    })
                }
                "render" => render = Some(PathBuf::from(value)),
                "size" => {
                    let (w, h) = value
                        .split_once('x')
                        .ok_or_else(|| format!("line {n}: size is WxH"))?;
                    size = Some((
                        w.trim()
                            .parse()
                            .map_err(|_| format!("line {n}: bad width"))?,
                        h.trim()
                            .parse()
                            .map_err(|_| format!("line {n}: bad height"))?,
                    ));
                }
                "threads" => {
                    threads = Some(
                        value
                            .parse()
                            .map_err(|_| format!("line {n}: bad thread count"))?,
                    )
                }
                "expect-pixel" => {
                    let (xy, rest) = value
                        .split_once('=')
                        .ok_or_else(|| format!("line {n}: expect-pixel: x y = r g b a"))?;
                    let xy: Vec<u32> = xy
                        .split_whitespace()
                        .map(|v| v.parse().map_err(|_| format!("line {n}: bad coordinate")))
                        .collect::<Result<_, _>>()?;
                    let (vals, tol) = match rest.split_once('~') {
                        Some((v, t)) => (
                            v,
                            t.trim()
                                .parse()
                                .map_err(|_| format!("line {n}: bad tolerance"))?,
                        ),
                        None => (rest, 1e-6),
                    };
                    let value: Vec<f32> = vals
                        .split_whitespace()
                        .map(|v| v.parse().map_err(|_| format!("line {n}: bad value `{v}`")))
                        .collect::<Result<_, _>>()?;
                    if xy.len() != 2 {
                        return Err(format!("line {n}: expect-pixel needs x and y"));
                    }
                    pixels.push(PixelExpect {
                        x: xy[0],
                        y: xy[1],
                        value,
                        tol,
                    });
                }
                "expect-run-error" => run_error = Some(value.to_string()),
                "expect-buffer" => {
                    let (name, rest) = value
                        .split_once('=')
                        .ok_or_else(|| format!("line {n}: expect-buffer: NAME = values"))?;
                    let (vals, tol) = match rest.split_once('~') {
                        Some((v, t)) => (
                            v,
                            t.trim()
                                .parse()
                                .map_err(|_| format!("line {n}: bad tolerance"))?,
                        ),
                        None => (rest, 1e-6),
                    };
                    let vals: Vec<f64> = vals
                        .split_whitespace()
                        .map(|v| v.parse().map_err(|_| format!("line {n}: bad value `{v}`")))
                        .collect::<Result<_, _>>()?;
                    let name = name.trim().to_string();
                    match buffers.iter_mut().find(|b| b.0 == name) {
                        Some(b) => {
                            b.1.extend(vals);
                            b.2 = tol;
                        }
                        None => buffers.push((name, vals, tol)),
                    }
                }
                "dispatch" => {
                    let parts: Vec<u32> = value
                        .split('x')
                        .map(|v| {
                            v.trim()
                                .parse()
                                .map_err(|_| format!("line {n}: dispatch is WxHxD"))
                        })
                        .collect::<Result<_, _>>()?;
                    if parts.is_empty() || parts.len() > 3 {
                        return Err(format!("line {n}: dispatch is WxHxD"));
                    }
                    let mut g = [1; 3];
                    g[..parts.len()].copy_from_slice(&parts);
                    dispatch = Some(g);
                }
                "buffer" => {
                    let (name, count) = value
                        .split_once('=')
                        .ok_or_else(|| format!("line {n}: buffer: NAME = COUNT"))?;
                    let count = count
                        .trim()
                        .parse()
                        .map_err(|_| format!("line {n}: bad buffer count"))?;
                    buffer_counts.push((name.trim().to_string(), count));
                }
                "expect-print" => prints.push(value.to_string()),
                "expect-counter" => {
                    let (name, v) = value
                        .split_once('=')
                        .ok_or_else(|| format!("line {n}: expect-counter: NAME = N"))?;
                    let v = v
                        .trim()
                        .parse()
                        .map_err(|_| format!("line {n}: expect-counter: NAME = N"))?;
                    counters.push((name.trim().to_string(), v));
                }
                "loop-limit" => {
                    loop_limit = Some(
                        value
                            .parse()
                            .map_err(|_| format!("line {n}: loop-limit: N"))?,
                    )
                }
                "expect-opaque-rays" => {
                    opaque_rays = Some(
                        value
                            .parse()
                            .map_err(|_| format!("line {n}: expect-opaque-rays: N"))?,
                    )
                }
                "expect-reorders" => {
                    reorders = Some(
                        value
                            .parse()
                            .map_err(|_| format!("line {n}: expect-reorders: N"))?,
                    )
                }
                "reorder-visible" => reorder_visible = true,
                "expect-packet-rays" => {
                    packet_rays = Some(
                        value
                            .parse()
                            .map_err(|_| format!("line {n}: expect-packet-rays: N"))?,
                    )
                }
                "expect-omm" => {
                    let bad = || format!("line {n}: expect-omm: RESOLVED SAVED");
                    let v: Vec<u64> = value
                        .split_whitespace()
                        .map(|w| w.parse().map_err(|_| bad()))
                        .collect::<Result<_, _>>()?;
                    let [resolved, saved] = v[..] else {
                        return Err(bad());
                    };
                    omm = Some((resolved, saved));
                }
                "expect-heat" => {
                    let bad = || format!("line {n}: expect-heat: KIND x y = N (or > N)");
                    let words: Vec<&str> = value.split_whitespace().collect();
                    let [kind, x, y, op, v] = words[..] else {
                        return Err(bad());
                    };
                    heat.push(HeatCheck {
                        kind: dxr_driver::HeatmapKind::from_name(kind).ok_or_else(bad)?,
                        x: x.parse().map_err(|_| bad())?,
                        y: y.parse().map_err(|_| bad())?,
                        greater: match op {
                            "=" => false,
                            ">" => true,
                            _ => return Err(bad()),
                        },
                        value: v.parse().map_err(|_| bad())?,
                    });
                }
                "wave-size" => {
                    wave_size = Some(
                        value
                            .parse()
                            .map_err(|_| format!("line {n}: wave-size: N"))?,
                    )
                }
                "printf-limit" => {
                    print_limit = Some(
                        value
                            .parse()
                            .map_err(|_| format!("line {n}: printf-limit: N"))?,
                    )
                }
                "printf-at" | "trace" => {
                    let v: Vec<u32> = value
                        .split(',')
                        .map(|p| p.trim().parse())
                        .collect::<Result<_, _>>()
                        .map_err(|_| format!("line {n}: {}: X,Y[,Z]", key.trim()))?;
                    if !(2..=3).contains(&v.len()) {
                        return Err(format!("line {n}: {}: X,Y[,Z]", key.trim()));
                    }
                    let at = Some([v[0], v[1], v.get(2).copied().unwrap_or(0)]);
                    if key.trim() == "trace" {
                        trace = at;
                    } else {
                        print_filter = at;
                    }
                }
                other => return Err(format!("line {n}: unknown directive `{other}`")),
            }
            continue;
        }
        if let Some((col, len, text)) = parse_annotation(line) {
            if last_code_line == 0 {
                return Err(format!("line {n}: an annotation needs a line above it"));
            }
            let (sev, rest) = text
                .split_once('[')
                .ok_or_else(|| format!("line {n}: annotation is `severity[CODE]: message`"))?;
            let (code, msg) = rest
                .split_once("]:")
                .ok_or_else(|| format!("line {n}: annotation is `severity[CODE]: message`"))?;
            expected.push(Expected {
                line: last_code_line,
                col,
                len,
                severity: sev.trim().to_string(),
                code: code.trim().to_string(),
                message: msg.trim().to_string(),
                notes: Vec::new(),
                at: n,
            });
            continue;
        }
        if let Some(note) = t
            .strip_prefix("//")
            .map(str::trim)
            .and_then(|r| r.strip_prefix("= "))
        {
            if let Some(e) = expected.last_mut() {
                if e.at + e.notes.len() as u32 + 1 == n {
                    e.notes.push(note.trim().to_string());
                    continue;
                }
            }
        }
        last_code_line = n;
    }
    let kind = kind.ok_or("missing `//@ test: check|ir|run`")?;
    Ok(TestFile {
        path: path.to_path_buf(),
        text: text.to_string(),
        kind,
        expected,
        render,
        size,
        pixels,
        run_error,
        threads,
        buffers,
        dispatch,
        buffer_counts,
        prints,
        print_limit,
        print_filter,
        trace,
        loop_limit,
        counters,
        wave_size,
        opaque_rays,
        heat,
        reorders,
        packet_rays,
        reorder_visible,
        omm,
    })
}

/// Compares a run's `printf` log with the `expect-print` lines.
fn check_prints(t: &TestFile, log: &dxr_runtime::PrintLog, problems: &mut Vec<String>) {
    let got = dxr_driver::print_lines(log);
    if !t.prints.is_empty() && got != t.prints {
        problems.push(format!(
            "printf log is\n  {}\nexpected\n  {}",
            got.join("\n  "),
            t.prints.join("\n  ")
        ));
    }
}

/// Compares diagnostics with annotations; returns the problems.
pub fn compare_diagnostics(t: &TestFile, sources: &SourceMap, diags: &[Diagnostic]) -> Vec<String> {
    let mut problems = Vec::new();
    let mut used = vec![false; t.expected.len()];
    for d in diags {
        let start = sources.line_col(d.span.file, d.span.start);
        let len = (d.span.end - d.span.start).max(1);
        let found = t.expected.iter().enumerate().position(|(i, e)| {
            !used[i]
                && e.line == start.line
                && e.col == start.column
                && e.len == len
                && e.code == d.code
                && e.severity == d.severity.as_str()
                && e.message == d.message
                && e.notes.iter().all(|n| d.notes.iter().any(|dn| dn == n))
        });
        match found {
            Some(i) => used[i] = true,
            None => problems.push(format!(
                "unexpected diagnostic at {}:{} (len {len}): {}[{}]: {}\n  notes: {:?}",
                start.line,
                start.column,
                d.severity.as_str(),
                d.code,
                d.message,
                d.notes
            )),
        }
    }
    for (e, u) in t.expected.iter().zip(used) {
        if !u {
            problems.push(format!(
                "missing diagnostic (annotation on line {}): line {} col {} len {}: {}[{}]: {} {:?}",
                e.at, e.line, e.col, e.len, e.severity, e.code, e.message, e.notes
            ));
        }
    }
    problems
}

/// Runs a `check` test.
pub fn run_check(t: &TestFile) -> Vec<String> {
    let mut sources = SourceMap::new();
    let file = sources.add(t.path.display().to_string(), t.text.clone());
    let opts = dxr_compiler::Options::default();
    let mut includes = dxr_driver::FsIncludes {
        dirs: t
            .path
            .parent()
            .map(|p| vec![p.join("include")])
            .unwrap_or_default(),
    };
    let checked = dxr_compiler::check_with(&mut sources, file, &opts, &mut includes);
    let mut problems = compare_diagnostics(t, &sources, &checked.diagnostics);
    // Every diagnostic must also render with its location (what users see).
    for d in &checked.diagnostics {
        let r = sources.render(d);
        if !r.contains(&format!("{}:", t.path.display())) || !r.contains('^') {
            problems.push(format!(
                "diagnostic renders without location or caret:\n{r}"
            ));
        }
    }
    problems
}

/// The IR text of an `ir` test, or the problems.
pub fn run_ir(t: &TestFile) -> Result<String, Vec<String>> {
    let mut sources = SourceMap::new();
    let file = sources.add(t.path.display().to_string(), t.text.clone());
    dxr_compiler::ir_text(&mut sources, file)
        .map_err(|d| d.iter().map(|d| sources.render(d)).collect())
}

/// Runs a `run` test.
pub fn run_render(t: &TestFile) -> Vec<String> {
    let target = match &t.render {
        Some(p) => t.path.parent().unwrap_or(Path::new(".")).join(p),
        None => t.path.clone(),
    };
    let run = match dxr_driver::load(&target) {
        Ok(r) => r,
        Err(e) => return vec![format!("cannot load {}: {e}", target.display())],
    };
    let opts = render_options(t);
    let result = dxr_driver::render(&run, &opts);
    let mut problems = check_render(t, &result);
    // The IR interpreter is the JIT's oracle: the same run through it must agree bit for bit
    // (but for `math = "fast"`, whose inline polynomials it does not model). It runs with
    // every TraceRay on the general visitor, so the opaque-triangle path is checked too.
    if run.spec.math.as_deref() == Some("fast") {
        return problems;
    }
    // Reordering changes the order threads run in, never what they compute.
    let reordered = result.as_ref().is_ok_and(|r| r.stats.reorders > 0);
    if reordered && !t.reorder_visible {
        let plain = dxr_driver::render(
            &run,
            &dxr_driver::RenderOptions {
                no_reorder: true,
                ..opts.clone()
            },
        );
        problems.extend(
            compare_runs(&result, &plain)
                .into_iter()
                .map(|p| format!("with and without reordering: {p}")),
        );
    }
    // Packets change the order rays are walked in, never what they hit.
    if result.as_ref().is_ok_and(|r| r.stats.packet_rays > 0) {
        let single = dxr_driver::render(
            &run,
            &dxr_driver::RenderOptions {
                no_packets: true,
                ..opts.clone()
            },
        );
        problems.extend(
            compare_runs(&result, &single)
                .into_iter()
                .map(|p| format!("with and without packets: {p}")),
        );
    }
    let interpreted = dxr_driver::render(
        &run,
        &dxr_driver::RenderOptions {
            backend: dxr_driver::Backend::Interpreter,
            visitor_traversal: true,
            ..opts
        },
    );
    problems.extend(compare_runs(&result, &interpreted));
    problems
}

/// Where two runs of one case (JIT and interpreter) differ, bit for bit.
pub fn compare_runs(
    jit: &Result<dxr_driver::Rendered, dxr_driver::RunError>,
    interp: &Result<dxr_driver::Rendered, dxr_driver::RunError>,
) -> Vec<String> {
    let mut out = Vec::new();
    match (jit, interp) {
        (Err(a), Err(b)) => {
            let (a, b) = (a.to_string(), b.to_string());
            if a != b {
                out.push(format!(
                    "interpreter: the error `{b}` differs from the JIT's `{a}`"
                ));
            }
        }
        (Ok(_), Err(b)) => out.push(format!("interpreter: failed with `{b}`; the JIT ran")),
        (Err(a), Ok(_)) => out.push(format!("interpreter: ran; the JIT failed with `{a}`")),
        (Ok(a), Ok(b)) => {
            // Words agree when equal, or both NaN where the word is a float: D3D leaves NaN
            // payloads and signs undefined (spec/precision.md), and they differ between
            // hardware paths.
            let same = |float: bool, p: u32, q: u32| {
                p == q || float && f32::from_bits(p).is_nan() && f32::from_bits(q).is_nan()
            };
            if let (Some(x), Some(y)) = (&a.image, &b.image) {
                let float = x.texel.scalar == dxr_abi::ElemScalar::Float;
                if let Some(i) = x
                    .data
                    .iter()
                    .zip(&y.data)
                    .position(|(p, q)| !same(float, *p, *q))
                {
                    out.push(format!(
                        "interpreter: image word {i} is {:#010x}, the JIT's {:#010x}",
                        y.data[i], x.data[i]
                    ));
                }
            }
            for (x, y) in a.buffers.iter().zip(&b.buffers) {
                let kinds = x.shape.word_kinds();
                let kind = |i: usize| (!kinds.is_empty()).then(|| kinds[i % kinds.len()]);
                let word = |w: &[u32], i: usize| w.get(i).copied().unwrap_or(0) as u64;
                // A double and its high word agree when their 64 bits do, or both are NaN.
                let same_at = |i: usize| match kind(i) {
                    Some(dxr_abi::ElemScalar::Double) => {
                        let p = word(&x.words, i) | word(&x.words, i + 1) << 32;
                        let q = word(&y.words, i) | word(&y.words, i + 1) << 32;
                        p == q || f64::from_bits(p).is_nan() && f64::from_bits(q).is_nan()
                    }
                    Some(dxr_abi::ElemScalar::High) => {
                        i > 0 && kind(i - 1) == Some(dxr_abi::ElemScalar::Double)
                            || x.words[i] == y.words[i]
                    }
                    k => same(
                        k.is_none() || k == Some(dxr_abi::ElemScalar::Float),
                        x.words[i],
                        y.words[i],
                    ),
                };
                if let Some(i) = (0..x.words.len().min(y.words.len())).find(|i| !same_at(*i)) {
                    out.push(format!(
                        "interpreter: buffer `{}` word {i} is {:#010x}, the JIT's {:#010x}",
                        x.name, y.words[i], x.words[i]
                    ));
                }
            }
            let (pa, pb) = (
                dxr_driver::print_lines(&a.stats.prints),
                dxr_driver::print_lines(&b.stats.prints),
            );
            if pa != pb {
                out.push(format!("interpreter: printed {pb:?}, the JIT {pa:?}"));
            }
            if a.counters != b.counters {
                out.push(format!(
                    "interpreter: counters {:?}, the JIT's {:?}",
                    b.counters, a.counters
                ));
            }
        }
    }
    out
}

/// The render options a case asks for (`//@ dispatch:`, `//@ buffer:`, …).
pub fn render_options(t: &TestFile) -> dxr_driver::RenderOptions {
    dxr_driver::RenderOptions {
        width: t.size.map(|s| s.0),
        height: t.size.map(|s| s.1),
        threads: t.threads,
        dispatch: t.dispatch,
        buffer_counts: t.buffer_counts.clone(),
        print_limit: t.print_limit,
        print_filter: t.print_filter.or(t.trace),
        trace: t.trace,
        loop_limit: t.loop_limit,
        wave_size: t.wave_size,
        heatmap: t.heat.first().map(|h| h.kind),
        ..Default::default()
    }
}

/// Checks a case's expectations against its render.
fn check_render(
    t: &TestFile,
    result: &Result<dxr_driver::Rendered, dxr_driver::RunError>,
) -> Vec<String> {
    let r = match result {
        Ok(r) => r,
        Err(e) => {
            let msg = e.to_string();
            let mut problems = match &t.run_error {
                Some(want) if msg.contains(want.as_str()) => Vec::new(),
                Some(want) => vec![format!("run error `{msg}` does not contain `{want}`")],
                None => vec![format!("render failed: {msg}")],
            };
            if let dxr_driver::RunError::Runtime(dxr_runtime::RuntimeError::Shader {
                prints, ..
            }) = e
            {
                check_prints(t, prints, &mut problems);
            }
            return problems;
        }
    };
    if let Some(want) = &t.run_error {
        return vec![format!(
            "expected a run error containing `{want}`, but the render succeeded"
        )];
    }
    let mut problems = Vec::new();
    if t.pixels.is_empty()
        && t.buffers.is_empty()
        && t.prints.is_empty()
        && t.counters.is_empty()
        && t.heat.is_empty()
    {
        problems.push(
            "a run test needs at least one `//@ expect-pixel:`, `//@ expect-buffer:` or `//@ expect-print:`".to_string(),
        );
    }
    check_prints(t, &r.stats.prints, &mut problems);
    if let Some(map) = &r.heatmap {
        for c in &t.heat {
            let m = dxr_driver::Heatmap::new(c.kind, &r.stats.heat, map.width, map.height);
            if c.x >= m.width || c.y >= m.height {
                problems.push(format!(
                    "heat check at ({}, {}) is outside the {}×{} grid",
                    c.x, c.y, m.width, m.height
                ));
                continue;
            }
            let got = m.at(c.x, c.y);
            let ok = if c.greater {
                got > c.value
            } else {
                got == c.value
            };
            if !ok {
                problems.push(format!(
                    "heatmap {} at ({}, {}) is {got}, expected {}{}",
                    c.kind.name(),
                    c.x,
                    c.y,
                    if c.greater { "more than " } else { "" },
                    c.value
                ));
            }
        }
    }
    if let Some(want) = t.packet_rays {
        #[cfg(target_arch = "x86_64")]
        let want = if std::is_x86_feature_detected!("avx2") {
            want
        } else {
            0
        };
        #[cfg(not(target_arch = "x86_64"))]
        let want = 0;
        if r.stats.packet_rays != want {
            problems.push(format!(
                "{} rays were walked in packets, expected {want}",
                r.stats.packet_rays
            ));
        }
    }
    if let Some(want) = t.omm {
        let got = (r.stats.omm_resolved, r.stats.any_hit_saved);
        if got != want {
            problems.push(format!(
                "opacity micromaps decided {} candidates and saved {} any-hit invocations, expected {} and {}",
                got.0, got.1, want.0, want.1
            ));
        }
    }
    if let Some(want) = t.reorders {
        if r.stats.reorders != want {
            problems.push(format!(
                "{} MaybeReorderThread calls reordered, expected {want}",
                r.stats.reorders
            ));
        }
    }
    if let Some(want) = t.opaque_rays {
        if r.stats.opaque_rays != want {
            problems.push(format!(
                "{} of {} rays took the opaque-triangle path, expected {want}",
                r.stats.opaque_rays, r.stats.rays
            ));
        }
    }
    for (name, want) in &t.counters {
        match r.counters.iter().find(|(n, _)| n == name) {
            Some((_, got)) if got == want => {}
            Some((_, got)) => {
                problems.push(format!("counter of `{name}` is {got}, expected {want}"))
            }
            None => problems.push(format!("no writable structured buffer `{name}`")),
        }
    }
    for (name, want, tol) in &t.buffers {
        let Some(b) = r.buffers.iter().find(|b| &b.name == name) else {
            problems.push(format!("no writable buffer `{name}` in the shader"));
            continue;
        };
        let got = b.numbers();
        let ok = got.len() == want.len()
            && got
                .iter()
                .zip(want)
                .all(|(a, b)| (a - b).abs() <= *tol || (a.is_nan() && b.is_nan()));
        if !ok {
            problems.push(format!(
                "buffer `{name}` is {got:?}, expected {want:?} ~{tol}"
            ));
        }
    }
    for p in &t.pixels {
        let Some(image) = &r.image else {
            problems.push("pixel checks, but the shader declares no output texture".into());
            break;
        };
        if p.x >= image.width || p.y >= image.height {
            problems.push(format!(
                "pixel ({}, {}) is outside the {}×{} image",
                p.x, p.y, image.width, image.height
            ));
            continue;
        }
        let got = image.texel_f32(p.x, p.y);
        let ok = got.len() == p.value.len()
            && got
                .iter()
                .zip(&p.value)
                .all(|(a, b)| (a - b).abs() <= p.tol);
        if !ok {
            problems.push(format!(
                "pixel ({}, {}) is {:?}, expected {:?} ~{}",
                p.x, p.y, got, p.value, p.tol
            ));
        }
    }
    problems
}

/// Every `.hlsl` file under `dir`, sorted.
pub fn collect(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "hlsl") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// xorshift64*: the fuzz-style tests' generator, so their inputs are the same on every run.
pub struct Rng(pub u64);

impl Rng {
    /// The next 64 random bits.
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// A number in `0..n` (0 when `n` is 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    /// An element of `xs`.
    pub fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }
}

/// The environment variable `name` parsed as a number, else `default` (the knobs that make
/// the fuzz-style tests run longer locally).
pub fn env_number<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn annotations_point_at_columns() {
        let src = "//@ test: check\nfloat x = y;\n//        ^ error[E0200]: cannot find `y` in this scope\n//        = help: did you mean `x`?\nRWTexture t;\n//^^^^^^^^^ error[E0201]: unknown type `RWTexture`\n";
        let t = parse_test(Path::new("a.hlsl"), src).unwrap();
        assert_eq!(t.expected.len(), 2);
        assert_eq!(
            (t.expected[0].line, t.expected[0].col, t.expected[0].len),
            (2, 11, 1)
        );
        assert_eq!(
            t.expected[0].notes,
            vec!["help: did you mean `x`?".to_string()]
        );
        assert_eq!(
            (t.expected[1].line, t.expected[1].col, t.expected[1].len),
            (5, 1, 9)
        );
    }
}
