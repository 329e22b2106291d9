//! The library half of `dxr-run check`: checking one file or run file with DXC-style options,
//! a check manifest (`dxr-check.toml`: entries as globs with their options, defaults inherited
//! from the top), a stable split of its entries into shards, and the JUnit report.

use crate::RunError;
use dxr_compiler::OptLevel;
use dxr_diag::{Diagnostic, SourceMap};
use rayon::prelude::*;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// How one file is checked: DXC's `-T -E -I -D -HV -WX` and `-enable-16bit-types`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CheckOptions {
    /// `-I`: include directories.
    pub include: Vec<PathBuf>,
    /// `-D NAME[=VALUE]`.
    pub defines: Vec<String>,
    /// `-E`: an entry point that must exist.
    pub entry: Option<String>,
    /// `-T`: `lib_6_3` or later, or `cs_6_0` or later.
    pub target: Option<String>,
    /// `-HV`: the language version (the rules are HLSL 2021's).
    pub hlsl_version: Option<String>,
    /// `-WX`: warnings are errors.
    pub werror: bool,
    /// `-enable-16bit-types`.
    pub sixteen_bit_types: bool,
}

impl CheckOptions {
    /// The compiler's options, or why the target is not supported; and a warning for an HLSL
    /// version other than 2021.
    pub fn compiler_options(&self) -> Result<(dxr_compiler::Options, Option<String>), String> {
        let minor = |prefix: &str| {
            self.target
                .as_deref()
                .and_then(|t| t.strip_prefix(prefix))
                .and_then(|m| m.parse::<u32>().ok())
        };
        let library = minor("lib_6_").is_some_and(|m| m >= 3);
        if let Some(t) = &self.target {
            if !library && minor("cs_6_").is_none() {
                return Err(format!("target `{t}` is not supported: ray-tracing shaders are libraries (lib_6_3 or later); compute shaders are cs_6_0 or later"));
            }
        }
        let warning = self
            .hlsl_version
            .as_ref()
            .filter(|v| !matches!(v.as_str(), "2021" | "202x"))
            .map(|v| format!("-HV {v}: shaders are checked with HLSL 2021 rules"));
        Ok((
            dxr_compiler::Options {
                defines: self
                    .defines
                    .iter()
                    .map(|d| crate::parse_define(d))
                    .collect(),
                library,
                sixteen_bit_types: self.sixteen_bit_types,
                shader_model: minor("lib_6_").or(minor("cs_6_")).map(|m| (6, m)),
                ..Default::default()
            },
            warning,
        ))
    }
}

/// What checking one file found.
pub struct Checked {
    /// The file as named on the command line or in the manifest.
    pub path: PathBuf,
    /// Its sources and diagnostics (empty when it could not be compiled at all).
    pub sources: SourceMap,
    /// The diagnostics, in source order.
    pub diagnostics: Vec<Diagnostic>,
    /// A file that could not be read, a bad run file or an unsupported target: exit code 3.
    pub io_error: Option<String>,
    /// A run file whose shader failed to compile: its rendered diagnostics.
    pub compile_error: Option<String>,
    /// `-WX` for this file.
    pub werror: bool,
    /// How long the check took.
    pub time: Duration,
}

impl Checked {
    /// Errors, counting a failed compile as one.
    pub fn errors(&self) -> usize {
        self.diagnostics.iter().filter(|d| d.is_error()).count()
            + self.compile_error.is_some() as usize
    }

    /// Warnings.
    pub fn warnings(&self) -> usize {
        self.diagnostics.iter().filter(|d| !d.is_error()).count()
    }

    /// Whether the file fails the check (errors, or warnings under `-WX`, or an IO error).
    pub fn failed(&self) -> bool {
        self.io_error.is_some() || self.errors() > 0 || (self.werror && self.warnings() > 0)
    }
}

/// Checks one shader file, or a run file or sample folder (its shader, then its pipeline
/// against the entry points: stages, payload and attribute types).
pub fn check_file(path: &Path, opts: &CheckOptions) -> Checked {
    let start = Instant::now();
    let mut out = Checked {
        path: path.to_path_buf(),
        sources: SourceMap::new(),
        diagnostics: Vec::new(),
        io_error: None,
        compile_error: None,
        werror: opts.werror,
        time: Duration::ZERO,
    };
    let compiler = match opts.compiler_options() {
        Ok((c, _)) => c,
        Err(e) => {
            out.io_error = Some(e);
            return out;
        }
    };
    if path.is_dir() || path.extension().is_some_and(|e| e == "toml") {
        check_run_file(path, &mut out);
    } else {
        match crate::read_source(path) {
            Err(e) => out.io_error = Some(format!("{}: {e}", path.display())),
            Ok(text) => {
                let mut includes = crate::FsIncludes {
                    dirs: opts.include.clone(),
                };
                let file = out.sources.add(path.display().to_string(), text);
                let checked =
                    dxr_compiler::check_with(&mut out.sources, file, &compiler, &mut includes);
                out.diagnostics = checked.diagnostics;
                if let Some(e) = &opts.entry {
                    if !checked.module.entries.iter().any(|x| &x.name == e) {
                        out.diagnostics.push(
                            Diagnostic::error(
                                "E0310",
                                dxr_diag::Span::new(file, 0, 0),
                                format!("no entry point named `{e}` (-E)"),
                            )
                            .with_label("in this file"),
                        );
                    }
                }
            }
        }
    }
    out.time = start.elapsed();
    out
}

fn check_run_file(path: &Path, out: &mut Checked) {
    let run = match crate::load(path) {
        Ok(r) => r,
        Err(e) => {
            out.io_error = Some(plain(&e));
            return;
        }
    };
    match crate::compile_run(&run, OptLevel::None) {
        Ok((lib, mut sources)) => {
            let mut diags = lib.warnings.clone();
            let pipeline = crate::pipeline_desc(&run, &lib).and_then(|d| {
                dxr_runtime::Pipeline::new(lib.reflection.clone(), lib.code(), &d)
                    .map_err(RunError::Runtime)
            });
            if let Err(e) = pipeline {
                let msg = match e {
                    RunError::Runtime(dxr_runtime::RuntimeError::Pipeline(m)) => m,
                    e => e.to_string(),
                };
                // Point at the [pipeline] table when the run file has one.
                let at = run.source.find("[pipeline]");
                let (start, len) = at.map_or((0, 0), |a| (a, "[pipeline]".len()));
                let file = sources.add(path.display().to_string(), run.source.clone());
                diags.push(
                    Diagnostic::error("E0500", dxr_diag::Span::new(file, start, start + len), msg)
                        .with_label("the pipeline this run file describes"),
                );
            }
            out.sources = sources;
            out.diagnostics = diags;
        }
        Err(RunError::Compile(text)) => out.compile_error = Some(text),
        Err(e) => out.io_error = Some(plain(&e)),
    }
}

/// A run error's message without the `error: ` its display starts with.
fn plain(e: &RunError) -> String {
    let s = e.to_string();
    let s = s.trim_end();
    s.strip_prefix("error: ").unwrap_or(s).to_string()
}

/// Checks every `(file, options)` on rayon's pool; the results in the same order. `done` is
/// called after each file (for a progress display).
pub fn check_all(files: &[(PathBuf, CheckOptions)], done: &(dyn Fn() + Sync)) -> Vec<Checked> {
    files
        .par_iter()
        .map(|(p, o)| {
            let c = check_file(p, o);
            done();
            c
        })
        .collect()
}

/// A check manifest, `dxr-check.toml`:
///
/// ```toml
/// [defaults]                       # options every entry starts from
/// target = "lib_6_3"
/// include = ["shaders/include"]    # relative to the manifest
/// defines = ["USE_AO=1"]
///
/// [[entry]]
/// files = ["shaders/**/*.hlsl"]    # globs or paths, relative to the manifest
/// exclude = ["shaders/**/*_inc.hlsl"]
/// defines = ["QUALITY=2"]          # added to the defaults' (so are include dirs)
/// entry = "RayGen"                 # scalars replace the defaults'
/// ```
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManifestFile {
    /// Options every entry inherits.
    #[serde(default)]
    pub defaults: ManifestOptions,
    /// The entries, in order.
    #[serde(default)]
    pub entry: Vec<ManifestEntry>,
}

/// Options in a manifest (`[defaults]` or an entry).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManifestOptions {
    /// `-T`.
    pub target: Option<String>,
    /// `-E`.
    pub entry: Option<String>,
    /// `-I`, relative to the manifest.
    #[serde(default)]
    pub include: Vec<PathBuf>,
    /// `-D`.
    #[serde(default)]
    pub defines: Vec<String>,
    /// `-HV`.
    pub hlsl_version: Option<String>,
    /// `-WX`.
    pub werror: Option<bool>,
    /// `-enable-16bit-types`.
    pub enable_16bit_types: Option<bool>,
}

/// One `[[entry]]`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManifestEntry {
    /// Globs or paths of shader files, run files or sample folders.
    pub files: Vec<String>,
    /// Globs of files to leave out.
    #[serde(default)]
    pub exclude: Vec<String>,
    /// The entry's options over the defaults.
    #[serde(flatten)]
    pub options: ManifestOptions,
}

impl ManifestOptions {
    /// `self` over `base`: lists append, scalars replace.
    fn over(&self, base: &CheckOptions, dir: &Path) -> CheckOptions {
        let mut o = base.clone();
        o.include.extend(self.include.iter().map(|i| dir.join(i)));
        o.defines.extend(self.defines.iter().cloned());
        if self.target.is_some() {
            o.target = self.target.clone();
        }
        if self.entry.is_some() {
            o.entry = self.entry.clone();
        }
        if self.hlsl_version.is_some() {
            o.hlsl_version = self.hlsl_version.clone();
        }
        if let Some(w) = self.werror {
            o.werror = w;
        }
        if let Some(s) = self.enable_16bit_types {
            o.sixteen_bit_types = s;
        }
        o
    }
}

/// A manifest's files, each once with its options (the first entry that names a file wins), in
/// path order; `name` is the path relative to the manifest with `/` separators, which shards
/// are computed from.
pub struct ManifestEntries {
    /// `(name, path, options)`.
    pub files: Vec<(String, PathBuf, CheckOptions)>,
}

/// Reads a manifest and expands its globs.
pub fn load_manifest(path: &Path) -> Result<ManifestEntries, RunError> {
    load_manifest_over(path, &CheckOptions::default())
}

/// [`load_manifest`] with `base` under the manifest's `[defaults]` (the command line's
/// options).
pub fn load_manifest_over(path: &Path, base: &CheckOptions) -> Result<ManifestEntries, RunError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| RunError::RunFile(format!("{}: {e}", path.display())))?;
    let m: ManifestFile =
        toml::from_str(&text).map_err(|e| RunError::RunFile(format!("{}: {e}", path.display())))?;
    let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
    let base = m.defaults.over(base, &dir);
    let mut files: Vec<(String, PathBuf, CheckOptions)> = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for (i, e) in m.entry.iter().enumerate() {
        let opts = e.options.over(&base, &dir);
        let exclude: Vec<glob::Pattern> = e
            .exclude
            .iter()
            .map(|x| {
                glob::Pattern::new(x).map_err(|err| {
                    RunError::RunFile(format!(
                        "{}: entry {}: exclude `{x}`: {err}",
                        path.display(),
                        i + 1
                    ))
                })
            })
            .collect::<Result<_, _>>()?;
        for pattern in &e.files {
            let full = dir.join(pattern);
            let matches: Vec<PathBuf> = glob::glob(&full.to_string_lossy())
                .map_err(|err| {
                    RunError::RunFile(format!(
                        "{}: entry {}: `{pattern}`: {err}",
                        path.display(),
                        i + 1
                    ))
                })?
                .filter_map(Result::ok)
                .collect();
            if matches.is_empty() {
                return Err(RunError::RunFile(format!(
                    "{}: entry {}: `{pattern}` matches no file",
                    path.display(),
                    i + 1
                )));
            }
            for p in matches {
                let rel = p.strip_prefix(&dir).unwrap_or(&p);
                let name = lexical(rel)
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect::<Vec<_>>()
                    .join("/");
                let p = lexical(&p);
                if exclude.iter().any(|x| x.matches(&name)) || !seen.insert(name.clone()) {
                    continue;
                }
                files.push((name, p, opts.clone()));
            }
        }
    }
    files.sort_by(|a, b| a.0.cmp(&b.0));
    Ok(ManifestEntries { files })
}

/// `a/b/../c` as `a/c`: `..` removed against the component before it, as written (the
/// manifest names paths; symbolic links are not followed).
fn lexical(p: &Path) -> PathBuf {
    use std::path::Component;
    let mut out: Vec<Component> = Vec::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.last(), Some(Component::Normal(_))) => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    out.iter().collect()
}

/// The shard (0-based, of `n`) a file belongs to: FNV-1a of its manifest-relative name, so a
/// file's shard depends on nothing but its name and `n`.
pub fn shard_of(name: &str, n: u32) -> u32 {
    let mut h = crate::fnv::Fnv1a::new();
    h.write(name.as_bytes());
    (h.finish() % n.max(1) as u64) as u32
}

/// `n` and the noun, plural but for one: `1 error`, `2 errors`.
pub fn count(n: usize, noun: &str) -> String {
    format!("{n} {noun}{}", if n == 1 { "" } else { "s" })
}

/// Parses `--shard I/N` (1 ≤ I ≤ N, as Jest and Playwright count) into `(I - 1, N)`.
pub fn parse_shard(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("--shard {s}: expected I/N with 1 <= I <= N, e.g. 2/4");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let i: u32 = i.trim().parse().map_err(|_| bad())?;
    let n: u32 = n.trim().parse().map_err(|_| bad())?;
    if n == 0 || i == 0 || i > n {
        return Err(bad());
    }
    Ok((i - 1, n))
}

/// One compile command's DXC options, for [`manifest_from_compile_commands`].
fn dxc_options(args: &[String], directory: &Path) -> (Option<PathBuf>, ManifestOptions) {
    let mut o = ManifestOptions::default();
    let mut file = None;
    let mut it = args.get(1..).unwrap_or(&[]).iter();
    // DXC takes `-T x`, `-Tx` and `/T x`; long options with one dash.
    let value = |flag: &str, a: &str, it: &mut std::slice::Iter<String>| {
        let rest = &a[flag.len()..];
        if rest.is_empty() {
            it.next().cloned()
        } else {
            Some(rest.trim_start_matches('=').to_string())
        }
    };
    while let Some(a) = it.next() {
        let a = a.as_str();
        let norm = a
            .strip_prefix('/')
            .map_or(a.to_string(), |r| format!("-{r}"));
        let n = norm.as_str();
        if n == "-WX" {
            o.werror = Some(true);
        } else if n == "-enable-16bit-types" {
            o.enable_16bit_types = Some(true);
        } else if n.starts_with("-HV") {
            o.hlsl_version = value("-HV", n, &mut it);
        } else if n.starts_with("-T") {
            o.target = value("-T", n, &mut it);
        } else if n.starts_with("-E") {
            o.entry = value("-E", n, &mut it);
        } else if n.starts_with("-I") {
            if let Some(d) = value("-I", n, &mut it) {
                o.include.push(directory.join(d));
            }
        } else if n.starts_with("-D") {
            if let Some(d) = value("-D", n, &mut it) {
                o.defines.push(d);
            }
        } else if matches!(n, "-Fo" | "-Fh" | "-Fd" | "-Fc" | "-Fre" | "-Frs" | "-Vn") {
            // Output options with a value.
            it.next();
        } else if !a.starts_with('-')
            && (a.ends_with(".hlsl") || a.ends_with(".hlsli") || a.ends_with(".fx"))
        {
            // A source file (`/src/a.hlsl` too: no DXC option ends in `.hlsl`).
            file = Some(directory.join(a));
        }
    }
    (file, o)
}

/// A check manifest from a compile database (`compile_commands.json`, as CMake writes it with
/// `CMAKE_EXPORT_COMPILE_COMMANDS`): one `[[entry]]` per command that compiles an `.hlsl` file,
/// with its `-T -E -I -D -HV -WX`. Paths are written relative to `manifest_dir` where they lie
/// under it (so shard names do not depend on where the tree is checked out), else absolute.
pub fn manifest_from_compile_commands(json: &str, manifest_dir: &Path) -> Result<String, RunError> {
    let db: Vec<serde_json::Value> = serde_json::from_str(json)
        .map_err(|e| RunError::RunFile(format!("compile commands: {e}")))?;
    let rel = |p: &Path| -> String {
        let p = lexical(p);
        let d = lexical(manifest_dir);
        let shown = p.strip_prefix(&d).map_or(p.clone(), |r| r.to_path_buf());
        shown.to_string_lossy().replace('\\', "/")
    };
    let quote = |s: &str| toml::Value::String(s.to_string()).to_string();
    let list = |v: &[String]| {
        format!(
            "[{}]",
            v.iter().map(|s| quote(s)).collect::<Vec<_>>().join(", ")
        )
    };
    let mut out = String::from(
        "# A check manifest made by `dxr-run import-compile-commands` from a compile database;\n# `dxr-run check --manifest` this file.\n",
    );
    let mut entries = 0;
    for (i, c) in db.iter().enumerate() {
        let directory = PathBuf::from(c["directory"].as_str().unwrap_or("."));
        let args: Vec<String> = if let Some(a) = c["arguments"].as_array() {
            a.iter()
                .filter_map(|x| x.as_str().map(String::from))
                .collect()
        } else if let Some(cmd) = c["command"].as_str() {
            shlex::split(cmd).ok_or_else(|| {
                RunError::RunFile(format!(
                    "compile commands: entry {}: cannot split its command",
                    i + 1
                ))
            })?
        } else {
            return Err(RunError::RunFile(format!(
                "compile commands: entry {} has neither `arguments` nor `command`",
                i + 1
            )));
        };
        let (from_args, o) = dxc_options(&args, &directory);
        let file = c["file"].as_str().map(|f| directory.join(f)).or(from_args);
        let Some(file) = file.filter(|f| {
            f.extension()
                .is_some_and(|e| e == "hlsl" || e == "hlsli" || e == "fx")
        }) else {
            continue;
        };
        entries += 1;
        out.push_str(&format!("\n[[entry]]\nfiles = [{}]\n", quote(&rel(&file))));
        if let Some(t) = &o.target {
            out.push_str(&format!("target = {}\n", quote(t)));
        }
        if let Some(e) = &o.entry {
            out.push_str(&format!("entry = {}\n", quote(e)));
        }
        if !o.include.is_empty() {
            let inc: Vec<String> = o.include.iter().map(|p| rel(p)).collect();
            out.push_str(&format!("include = {}\n", list(&inc)));
        }
        if !o.defines.is_empty() {
            out.push_str(&format!("defines = {}\n", list(&o.defines)));
        }
        if let Some(v) = &o.hlsl_version {
            out.push_str(&format!("hlsl_version = {}\n", quote(v)));
        }
        if o.werror == Some(true) {
            out.push_str("werror = true\n");
        }
        if o.enable_16bit_types == Some(true) {
            out.push_str("enable_16bit_types = true\n");
        }
    }
    if entries == 0 {
        return Err(RunError::RunFile(
            "compile commands: no command compiles an .hlsl file".into(),
        ));
    }
    Ok(out)
}

fn xml_escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            // XML 1.0 allows only these control characters.
            c if (c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r') => {}
            c => o.push(c),
        }
    }
    o
}

/// The results as JUnit XML (the Ant/Jenkins schema GitHub, GitLab and Jenkins read): one
/// `testsuite` "dxr-check", a `testcase` per file, a `failure` with the diagnostics in gnu
/// form for a file that fails, an `error` for one that could not be checked, and warnings of a
/// passing file in its `system-out`.
pub fn junit(results: &[Checked]) -> String {
    let failures = results
        .iter()
        .filter(|r| r.io_error.is_none() && r.failed())
        .count();
    let errors = results.iter().filter(|r| r.io_error.is_some()).count();
    let time: f64 = results.iter().map(|r| r.time.as_secs_f64()).sum();
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str(&format!(
        "<testsuites name=\"dxr-check\" tests=\"{}\" failures=\"{failures}\" errors=\"{errors}\" time=\"{time:.3}\">\n",
        results.len()
    ));
    x.push_str(&format!(
        "  <testsuite name=\"dxr-check\" tests=\"{}\" failures=\"{failures}\" errors=\"{errors}\" skipped=\"0\" time=\"{time:.3}\">\n",
        results.len()
    ));
    for r in results {
        let name = xml_escape(&r.path.display().to_string());
        let text =
            crate::report::render_lines(crate::report::Format::Gnu, &r.sources, &r.diagnostics);
        x.push_str(&format!(
            "    <testcase name=\"{name}\" classname=\"dxr-check\" time=\"{:.3}\"",
            r.time.as_secs_f64()
        ));
        if let Some(e) = &r.io_error {
            x.push_str(&format!(
                ">\n      <error message=\"{}\" type=\"io\"/>\n    </testcase>\n",
                xml_escape(e)
            ));
        } else if r.failed() {
            let body = r.compile_error.clone().unwrap_or_default() + &text;
            x.push_str(&format!(
                ">\n      <failure message=\"{}, {}\" type=\"diagnostics\">{}</failure>\n    </testcase>\n",
                count(r.errors(), "error"),
                count(r.warnings(), "warning"),
                xml_escape(&body)
            ));
        } else if !text.is_empty() {
            x.push_str(&format!(
                ">\n      <system-out>{}</system-out>\n    </testcase>\n",
                xml_escape(&text)
            ));
        } else {
            x.push_str("/>\n");
        }
    }
    x.push_str("  </testsuite>\n</testsuites>\n");
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_are_a_partition_and_stable() {
        let names: Vec<String> = (0..500).map(|i| format!("shaders/f{i}.hlsl")).collect();
        for n in [1u32, 2, 7] {
            let mut count = vec![0; n as usize];
            for name in &names {
                let s = shard_of(name, n);
                assert!(s < n);
                count[s as usize] += 1;
            }
            assert_eq!(count.iter().sum::<usize>(), names.len());
            // Roughly even: no shard has less than half its share.
            assert!(
                count.iter().all(|c| *c * 2 * n as usize >= names.len()),
                "{count:?}"
            );
        }
        // Fixed values (FNV-1a 64 of the name): the split may never change between versions.
        assert_eq!(shard_of("a.hlsl", 7), (10857085805047302509u64 % 7) as u32);
        assert_eq!(shard_of("a.hlsl", 7), 3);
    }

    #[test]
    fn shard_arguments_count_from_one() {
        assert_eq!(parse_shard("1/4"), Ok((0, 4)));
        assert_eq!(parse_shard("4/4"), Ok((3, 4)));
        assert!(parse_shard("0/4").is_err());
        assert!(parse_shard("5/4").is_err());
        assert!(parse_shard("1/0").is_err());
        assert!(parse_shard("x").is_err());
    }

    #[test]
    fn junit_escapes_and_counts() {
        let ok = Checked {
            path: "a<b>.hlsl".into(),
            sources: SourceMap::new(),
            diagnostics: Vec::new(),
            io_error: None,
            compile_error: None,
            werror: false,
            time: Duration::from_millis(5),
        };
        let bad = Checked {
            path: "missing.hlsl".into(),
            io_error: Some("missing.hlsl: no such file".into()),
            ..Checked {
                sources: SourceMap::new(),
                diagnostics: Vec::new(),
                compile_error: None,
                werror: false,
                time: Duration::ZERO,
                path: PathBuf::new(),
                io_error: None,
            }
        };
        let x = junit(&[ok, bad]);
        assert!(x.contains("name=\"a&lt;b&gt;.hlsl\""), "{x}");
        assert!(x.contains("tests=\"2\" failures=\"0\" errors=\"1\""), "{x}");
        assert!(
            x.contains("<error message=\"missing.hlsl: no such file\""),
            "{x}"
        );
    }
}
