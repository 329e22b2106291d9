//! Loading a run: run files, sample folders and bare shaders (with the embedded default scene and camera), `--set` overrides, includes and defines, compiling.

use super::*;

/// Finds `#include`d files on disk: `"…"` first next to the including file, then in the
/// include directories in order; `<…>` only in the include directories.
pub struct FsIncludes {
    /// `-I` directories, in search order.
    pub dirs: Vec<PathBuf>,
}

impl dxr_compiler::IncludeHandler for FsIncludes {
    fn include(
        &mut self,
        path: &str,
        angled: bool,
        includer: &str,
    ) -> Result<(String, String), String> {
        let mut candidates = Vec::new();
        if !angled {
            let base = Path::new(includer).parent().unwrap_or(Path::new(""));
            candidates.push(base.join(path));
        }
        candidates.extend(self.dirs.iter().map(|d| d.join(path)));
        for c in &candidates {
            if c.is_file() {
                return read_source(c)
                    .map(|t| (c.display().to_string(), t))
                    .map_err(|e| format!("{}: {e}", c.display()));
            }
        }
        // Trees written on Windows spell includes with `\` and in any case; the preprocessor
        // warns (W0006) when the file found is spelled differently.
        for c in &candidates {
            if let Some(found) = find_ignoring_case(c) {
                return read_source(&found)
                    .map(|t| (found.display().to_string(), t))
                    .map_err(|e| format!("{}: {e}", found.display()));
            }
        }
        let searched: Vec<String> = candidates.iter().map(|c| c.display().to_string()).collect();
        Err(format!("not found (searched: {})", searched.join(", ")))
    }
}

/// Parses `NAME` or `NAME=VALUE`.
pub fn parse_define(d: &str) -> (String, String) {
    match d.split_once('=') {
        Some((n, v)) => (n.to_string(), v.to_string()),
        // `-D NAME` defines NAME as 1; `-D NAME=` defines it empty (C, DXC).
        None => (d.to_string(), "1".to_string()),
    }
}

/// A loaded run: the resolved run file and the shader source.
#[derive(Debug, Clone)]
pub struct Run {
    /// The run description (defaults filled in later, from the shader's reflection).
    pub spec: RunFile,
    /// The shader file.
    pub shader_path: PathBuf,
    /// The shader text.
    pub shader_text: String,
    /// Further shader files of the library (`shader = [...]`), with their text.
    pub more_shaders: Vec<(PathBuf, String)>,
    /// Where relative paths in the run file are resolved.
    pub base_dir: PathBuf,
    /// The run file's TOML text (for `--set` overrides).
    pub source: String,
}

impl Run {
    /// Applies `key=value` overrides (`dispatch.width=64`, `camera.vfov=30`,
    /// `cbuffer.albedo=[1, 0, 0]`); values are TOML, or strings when they do not parse.
    pub fn apply_sets(&mut self, sets: &[String]) -> Result<(), RunError> {
        if sets.is_empty() {
            return Ok(());
        }
        let mut table: toml::Table = self
            .source
            .parse()
            .map_err(|e| RunError::RunFile(format!("run file: {e}")))?;
        // `--set camera.vfov=20` on a file without a [camera]: start from the default camera,
        // so one field can change without restating the others.
        if sets.iter().any(|s| s.trim_start().starts_with("camera."))
            && !table.contains_key("camera")
        {
            let c = default_camera();
            let arr = |v: [f32; 3]| {
                toml::Value::Array(v.iter().map(|x| toml::Value::Float(*x as f64)).collect())
            };
            let mut cam = toml::Table::new();
            cam.insert("position".into(), arr(c.position));
            cam.insert("look_at".into(), arr(c.look_at));
            cam.insert("up".into(), arr(c.up));
            cam.insert("vfov".into(), toml::Value::Float(c.vfov as f64));
            table.insert("camera".into(), toml::Value::Table(cam));
        }
        for s in sets {
            let (key, value) = s
                .split_once('=')
                .ok_or_else(|| RunError::RunFile(format!("--set {s}: expected key=value")))?;
            let value: toml::Value = match format!("v = {value}").parse::<toml::Table>() {
                Ok(mut t) => t
                    .remove("v")
                    .unwrap_or(toml::Value::String(value.to_string())),
                Err(_) => toml::Value::String(value.to_string()),
            };
            let parts: Vec<&str> = key.trim().split('.').collect();
            let mut cur = &mut table;
            for p in &parts[..parts.len() - 1] {
                let entry = cur
                    .entry(p.to_string())
                    .or_insert_with(|| toml::Value::Table(Default::default()));
                cur = match entry {
                    toml::Value::Table(t) => t,
                    _ => {
                        return Err(RunError::RunFile(format!(
                            "--set {s}: `{p}` is not a table"
                        )))
                    }
                };
            }
            cur.insert(parts[parts.len() - 1].to_string(), value);
        }
        let text = toml::to_string(&table).map_err(|e| RunError::RunFile(format!("--set: {e}")))?;
        self.spec = runfile::parse(&text).map_err(|e| RunError::RunFile(format!("--set: {e}")))?;
        self.source = text;
        Ok(())
    }
}

/// The file `p` names when `\` separates directories and case does not matter, as on
/// Windows: each component is matched exactly, else case-insensitively.
fn find_ignoring_case(p: &Path) -> Option<PathBuf> {
    let text = p.to_string_lossy().replace('\\', "/");
    let mut cur = if text.starts_with('/') {
        PathBuf::from("/")
    } else {
        PathBuf::new()
    };
    for comp in text.split('/').filter(|c| !c.is_empty()) {
        let exact = cur.join(comp);
        if comp == "." || comp == ".." || exact.exists() {
            cur = exact;
            continue;
        }
        let dir = if cur.as_os_str().is_empty() {
            Path::new(".")
        } else {
            cur.as_path()
        };
        let lower = comp.to_lowercase();
        let entry = std::fs::read_dir(dir)
            .ok()?
            .filter_map(|e| e.ok())
            .find(|e| e.file_name().to_string_lossy().to_lowercase() == lower)?;
        cur = cur.join(entry.file_name());
    }
    cur.is_file().then_some(cur)
}

pub(super) fn read(path: &Path) -> Result<String, RunError> {
    read_source(path).map_err(|e| RunError::Io(path.to_path_buf(), e))
}

/// A source file's text as DXC reads it: a UTF-8 byte-order mark dropped, and bytes that are
/// not UTF-8 (a Latin-1 `é` in a comment, common in engine trees) read as U+FFFD instead of
/// failing the whole file.
pub fn read_source(path: &Path) -> std::io::Result<String> {
    let bytes = std::fs::read(path)?;
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&bytes);
    Ok(String::from_utf8_lossy(bytes).into_owned())
}

/// Loads a run from a sample folder (its `run.toml`, or its only `.hlsl` file), a run file, or an
/// `.hlsl` file (which then runs with the embedded default scene and camera).
pub fn load(path: &Path) -> Result<Run, RunError> {
    if path.is_dir() {
        let toml = path.join("run.toml");
        if toml.is_file() {
            return load(&toml);
        }
        let mut hlsl: Vec<PathBuf> = std::fs::read_dir(path)
            .map_err(|e| RunError::Io(path.to_path_buf(), e))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "hlsl"))
            .collect();
        hlsl.sort();
        return match hlsl.as_slice() {
            [one] => load(one),
            [] => Err(RunError::RunFile(format!(
                "{}: no run.toml and no .hlsl file in this folder",
                path.display()
            ))),
            _ => Err(RunError::RunFile(format!(
                "{}: several .hlsl files and no run.toml to say which one runs",
                path.display()
            ))),
        };
    }
    let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    match path.extension().and_then(|e| e.to_str()) {
        Some("toml") => {
            let text = read(path)?;
            let spec = runfile::parse(&text)
                .map_err(|e| RunError::RunFile(format!("{}: {e}", path.display())))?;
            let files = spec.shader.files();
            let Some(first) = files.first() else {
                return Err(RunError::RunFile(format!(
                    "{}: `shader` names no file",
                    path.display()
                )));
            };
            let shader_path = base_dir.join(first);
            let shader_text = read(&shader_path)?;
            let mut more_shaders = Vec::new();
            for f in &files[1..] {
                let p = base_dir.join(f);
                let t = read(&p)?;
                more_shaders.push((p, t));
            }
            Ok(Run {
                source: text,
                spec,
                shader_path,
                shader_text,
                more_shaders,
                base_dir,
            })
        }
        Some("hlsl") | Some("hlsli") => {
            let shader_text = read(path)?;
            let name = path
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default();
            // A `/*@run … */` block in the shader is its run file.
            let source = match embedded_run(&shader_text) {
                Some(toml) => format!("shader = {name:?}\n{toml}"),
                None => format!("shader = {name:?}\n"),
            };
            let spec = runfile::parse(&source).map_err(|e| {
                RunError::RunFile(format!("{} (the /*@run*/ block): {e}", path.display()))
            })?;
            Ok(Run {
                source,
                spec,
                shader_path: path.to_path_buf(),
                shader_text,
                more_shaders: Vec::new(),
                base_dir,
            })
        }
        _ => Err(RunError::RunFile(format!(
            "{}: expected a sample folder, a .toml run file or an .hlsl file",
            path.display()
        ))),
    }
}

/// The text of a `/*@run … */` block, if the shader has one.
pub fn embedded_run(text: &str) -> Option<&str> {
    let start = text.find("/*@run")? + "/*@run".len();
    let end = text[start..].find("*/")? + start;
    Some(&text[start..end])
}

/// The embedded default scene: an octahedron of radius 1 around the origin.
pub fn default_scene() -> TriangleMesh {
    let positions = vec![
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ];
    let indices = vec![
        [2, 4, 0],
        [2, 1, 4],
        [2, 5, 1],
        [2, 0, 5],
        [3, 0, 4],
        [3, 4, 1],
        [3, 1, 5],
        [3, 5, 0],
    ];
    TriangleMesh { positions, indices }
}

/// The embedded default camera: 3 units in front of the origin, looking at it.
pub fn default_camera() -> CameraSpec {
    CameraSpec {
        near: None,
        far: None,
        position: [0.0, 0.6, -3.2],
        look_at: [0.0, 0.0, 0.0],
        up: [0.0, 1.0, 0.0],
        vfov: 45.0,
        fields: None,
        auto: false,
    }
}

/// The pinhole basis for a camera: `(U, V, W)` such that the ray through normalized device
/// coordinates `(x, y)` has direction `x·U + y·V + W` (D3D's left-handed convention).
pub fn camera_basis(c: &CameraSpec, aspect: f32) -> (Vec3, Vec3, Vec3) {
    let pos = Vec3::from_array(c.position);
    let w = (Vec3::from_array(c.look_at) - pos).normalize();
    let u = Vec3::from_array(c.up).cross(w).normalize();
    let v = w.cross(u);
    let h = (c.vfov.to_radians() * 0.5).tan();
    (u * h * aspect, v * h, w)
}

/// The inverse of the camera's view-projection matrix (D3D conventions: left-handed view,
/// NDC y up and z in [0, 1]), in HLSL element order for the row-vector convention of
/// DirectXMath and the D3D12 samples: `mul(float4(ndc, z, 1), M)` is the homogeneous world
/// point. Its rays agree with [`camera_basis`]'s.
pub fn inverse_view_projection(c: &CameraSpec, aspect: f32) -> [f32; 16] {
    // In f64: the inverse of a projection with a near plane of 0.01 loses digits in f32.
    let d = |v: [f32; 3]| glam::DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64);
    let view = glam::dcamera::lh::view::look_at_mat4(d(c.position), d(c.look_at), d(c.up));
    let proj = glam::dcamera::lh::proj::directx::perspective(
        (c.vfov as f64).to_radians(),
        aspect as f64,
        c.near.unwrap_or(0.01) as f64,
        c.far.unwrap_or(1000.0) as f64,
    );
    // glam multiplies column vectors; the row-vector matrix is the transpose, whose rows are
    // glam's columns.
    (proj * view).inverse().to_cols_array().map(|x| x as f32)
}

/// Compiles a run's shader, reporting diagnostics rendered against its source, with the run
/// file's `math` mode.
pub fn compile_run(run: &Run, opt: OptLevel) -> Result<(Library, SourceMap), RunError> {
    compile_run_with(run, opt, None)
}

/// The run file's `math` setting.
pub fn run_math_mode(run: &Run) -> Result<MathMode, RunError> {
    match &run.spec.math {
        None => Ok(MathMode::default()),
        Some(m) => MathMode::from_name(m).ok_or_else(|| {
            RunError::RunFile(format!(
                "math = \"{m}\": expected \"dxc\", \"precise\" or \"fast\""
            ))
        }),
    }
}

/// [`compile_run`] with `math` overriding the run file's setting.
pub fn compile_run_with(
    run: &Run,
    opt: OptLevel,
    math: Option<MathMode>,
) -> Result<(Library, SourceMap), RunError> {
    compile_run_for(run, opt, math, Backend::Jit)
}

/// [`compile_run_with`] for a backend (native code or the IR interpreter).
pub fn compile_run_for(
    run: &Run,
    opt: OptLevel,
    math: Option<MathMode>,
    backend: Backend,
) -> Result<(Library, SourceMap), RunError> {
    let math = match math {
        Some(m) => m,
        None => run_math_mode(run)?,
    };
    let mut sources = SourceMap::new();
    let mut files = vec![sources.add(
        run.shader_path.display().to_string(),
        run.shader_text.clone(),
    )];
    for (p, t) in &run.more_shaders {
        files.push(sources.add(p.display().to_string(), t.clone()));
    }
    let opts = Options {
        opt_level: opt,
        keep_clif: false,
        keep_asm: false,
        defines: run
            .spec
            .defines
            .iter()
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect(),
        array_sizes: run.spec.array_sizes(),
        // A run launches `[numthreads]` functions with or without `[shader("compute")]`.
        library: false,
        sixteen_bit_types: false,
        shader_model: None,
        math,
        backend,
    };
    let mut includes = FsIncludes {
        dirs: run
            .spec
            .include_dirs
            .iter()
            .map(|d| run.base_dir.join(d))
            .collect(),
    };
    match dxr_compiler::compile_files_with(&mut sources, &files, &opts, &mut includes) {
        Ok(lib) => Ok((lib, sources)),
        Err(diags) => Err(RunError::Compile(render_diagnostics(&sources, &diags))),
    }
}

/// Renders diagnostics clang-style, followed by a count line.
pub fn render_diagnostics(sources: &SourceMap, diags: &[Diagnostic]) -> String {
    let mut out = String::new();
    for d in diags {
        out.push_str(&sources.render(d));
    }
    out.push_str(&count_line(diags));
    out
}

/// `error: 3 errors generated` (and warnings), or nothing when there is no error.
pub fn count_line(diags: &[Diagnostic]) -> String {
    let errors = diags.iter().filter(|d| d.is_error()).count();
    let warnings = diags.len() - errors;
    if errors == 0 {
        return String::new();
    }
    let plural = |n: usize| if n == 1 { "" } else { "s" };
    let w = if warnings > 0 {
        format!(" and {warnings} warning{}", plural(warnings))
    } else {
        String::new()
    };
    format!("error: {errors} error{}{w} generated\n", plural(errors))
}
