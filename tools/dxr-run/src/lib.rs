//! Run files, the embedded default scene, and rendering: what `dxr-run render` does, as a library
//! so that tests and benchmarks take the same path as the command line.
//!
//! All file IO of the project lives here and in `main.rs`.

pub mod mesh;
pub mod report;
pub mod runfile;
pub mod scene_data;

use dxr_abi::BindingKind;
use dxr_compiler::{Library, OptLevel, Options};
use dxr_diag::{Diagnostic, SourceMap};
use dxr_runtime::{
    AccelerationStructure, Bindings, DispatchOptions, DispatchStats, HitGroupDesc, Pipeline,
    PipelineDesc, Resource, RuntimeError, Stage, Texture,
};
use dxr_scene::TriangleMesh;
use glam::Vec3;
use runfile::{CameraSpec, RunFile};
use scene_data::{MeshAttributes, SceneData};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Why a run failed, with the exit code the CLI uses for it.
#[derive(Debug)]
pub enum RunError {
    /// A file could not be read or written (exit 3).
    Io(PathBuf, std::io::Error),
    /// The run file or scene is wrong (exit 3).
    RunFile(String),
    /// The shader did not compile (exit 1): rendered diagnostics.
    Compile(String),
    /// A shader faulted or a binding was wrong at run time (exit 4).
    Runtime(RuntimeError),
}

impl RunError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            RunError::Compile(_) => 1,
            RunError::Io(..) | RunError::RunFile(_) => 3,
            RunError::Runtime(_) => 4,
        }
    }
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Io(p, e) => write!(f, "error: {}: {e}", p.display()),
            RunError::RunFile(m) => write!(f, "error: {m}"),
            RunError::Compile(d) => write!(f, "{d}"),
            RunError::Runtime(e) => write!(f, "error: {e}"),
        }
    }
}

impl std::error::Error for RunError {}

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
                return std::fs::read_to_string(c)
                    .map(|t| (c.display().to_string(), t))
                    .map_err(|e| format!("{}: {e}", c.display()));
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
        None => (d.to_string(), String::new()),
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

fn read(path: &Path) -> Result<String, RunError> {
    std::fs::read_to_string(path).map_err(|e| RunError::Io(path.to_path_buf(), e))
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

/// Options from the command line that override the run file.
#[derive(Clone, Debug, Default)]
pub struct RenderOptions {
    /// Override the dispatch width.
    pub width: Option<u32>,
    /// Override the dispatch height.
    pub height: Option<u32>,
    /// Worker threads.
    pub threads: Option<usize>,
    /// Cranelift optimization level.
    pub opt_level: OptLevel,
    /// Counts finished dispatch tiles (for a progress bar).
    pub progress: Option<Arc<dxr_runtime::Progress>>,
    /// `--dispatch W×H×D`: run over this grid (thread groups for a compute shader) with an
    /// empty scene unless the run file describes one, and no output image required.
    pub dispatch: Option<[u32; 3]>,
    /// `--buffer NAME=COUNT`: element counts of writable buffers the run file does not fill.
    pub buffer_counts: Vec<(String, u32)>,
    /// `printf` lines to keep (the lowest threads' first ones); `None`: the runtime's default.
    pub print_limit: Option<usize>,
    /// Keep only the `printf` lines of the thread at this dispatch index.
    pub print_filter: Option<[u32; 3]>,
    /// Log the pipeline's events for the thread at this dispatch index (`--trace`).
    pub trace: Option<[u32; 3]>,
    /// Loop iterations a dispatch thread may run (`--loop-limit`); `None`: the runtime's
    /// default.
    pub loop_limit: Option<u64>,
}

/// The `printf` log as the CLI prints it: `[x, y, z] Entry: text`, a line per printed line,
/// then how many lines the limit dropped.
pub fn print_lines(log: &dxr_runtime::PrintLog) -> Vec<String> {
    let mut out = Vec::new();
    for p in &log.lines {
        let [x, y, z] = p.index;
        let text = p.text.strip_suffix('\n').unwrap_or(&p.text);
        for line in text.split('\n') {
            out.push(format!("[{x}, {y}, {z}] {}: {line}", p.shader));
        }
    }
    if log.dropped > 0 {
        out.push(format!(
            "… {} more printf lines not kept (--printf-limit)",
            log.dropped
        ));
    }
    out
}

/// Time per phase of a render.
#[derive(Clone, Copy, Debug, Default)]
pub struct PhaseTimings {
    /// Running the preprocessor.
    pub preprocess: Duration,
    /// Reading mesh files.
    pub load: Duration,
    /// Lexing and parsing.
    pub parse: Duration,
    /// Semantic checks and lowering.
    pub check: Duration,
    /// Cranelift.
    pub jit: Duration,
    /// BVH construction.
    pub bvh: Duration,
    /// DispatchRays.
    pub dispatch: Duration,
}

/// The result of a render.
pub struct Rendered {
    /// The output texture (`None` when the shader declares none, which only a `--dispatch`
    /// or compute run allows).
    pub image: Option<Texture>,
    /// Dispatch statistics.
    pub stats: DispatchStats,
    /// Phase timings.
    pub timings: PhaseTimings,
    /// Where the run file says to write the image, if it says.
    pub output_file: Option<PathBuf>,
    /// Rendered compiler warnings (may be empty).
    pub warnings: String,
    /// The contents of every writable buffer after the dispatch.
    pub buffers: Vec<BufferDump>,
    /// The hidden counter of every writable buffer after the dispatch.
    pub counters: Vec<(String, u32)>,
}

/// A writable buffer's contents after a dispatch.
#[derive(Clone, Debug)]
pub struct BufferDump {
    /// The binding name.
    pub name: String,
    /// The words, element after element.
    pub words: Vec<u32>,
    /// The element's structure.
    pub shape: dxr_abi::ElemShape,
}

impl BufferDump {
    /// Every value as a number of its scalar kind (floats, signed or unsigned integers; a
    /// 64-bit value from its two words; padding left out).
    pub fn numbers(&self) -> Vec<f64> {
        use dxr_runtime::ElemScalar as K;
        let kinds = self.shape.word_kinds();
        let n = kinds.len().max(1);
        let mut out = Vec::new();
        for (i, w) in self.words.iter().enumerate() {
            let wide = || {
                let hi = self.words.get(i + 1).copied().unwrap_or(0) as u64;
                (hi << 32) | *w as u64
            };
            out.push(match kinds.get(i % n) {
                Some(K::Float) => f32::from_bits(*w) as f64,
                Some(K::Int) => *w as i32 as f64,
                Some(K::Double) => f64::from_bits(wide()),
                Some(K::Int64) => wide() as i64 as f64,
                Some(K::Uint64) => wide() as f64,
                Some(K::High | K::Pad) => continue,
                _ => *w as f64,
            });
        }
        // Column-major matrices: back to HLSL (row-by-row) order.
        let order = self.shape.memory_order();
        if order.iter().enumerate().any(|(i, o)| i != *o) && !order.is_empty() {
            for chunk in out.chunks_mut(order.len()) {
                if chunk.len() == order.len() {
                    let mem = chunk.to_vec();
                    for (p, o) in order.iter().enumerate() {
                        chunk[*o] = mem[p];
                    }
                }
            }
        }
        out
    }

    /// The buffer as JSON: an array of elements, each a number, an array (vectors, matrix
    /// rows, arrays) or an object (structs).
    pub fn to_json(&self) -> serde_json::Value {
        let n = self.shape.words().max(1);
        let elems = self
            .words
            .chunks(n)
            .map(|c| {
                let mut it = c.iter().copied();
                json_value(&self.shape, &mut it)
            })
            .collect();
        serde_json::Value::Array(elems)
    }
}

/// One value of kind `k` from the next word (two for 64-bit kinds).
fn json_scalar(
    k: dxr_runtime::ElemScalar,
    words: &mut impl Iterator<Item = u32>,
) -> serde_json::Value {
    use dxr_runtime::ElemScalar as K;
    let lo = words.next().unwrap_or(0);
    let mut wide = || ((words.next().unwrap_or(0) as u64) << 32) | lo as u64;
    // JSON has no NaN or infinity: those become strings.
    let float = |f: f64| {
        if f.is_finite() {
            serde_json::json!(f)
        } else {
            serde_json::json!(f.to_string())
        }
    };
    match k {
        K::Float => {
            let f = f32::from_bits(lo);
            if f.is_finite() {
                serde_json::json!(f)
            } else {
                serde_json::json!(f.to_string())
            }
        }
        K::Int => serde_json::json!(lo as i32),
        K::Bool => serde_json::json!(lo != 0),
        K::Double => float(f64::from_bits(wide())),
        K::Int64 => serde_json::json!(wide() as i64),
        K::Uint64 => serde_json::json!(wide()),
        _ => serde_json::json!(lo),
    }
}

fn json_value(s: &dxr_abi::ElemShape, words: &mut impl Iterator<Item = u32>) -> serde_json::Value {
    use dxr_abi::ElemShape as S;
    match s {
        S::Scalar(k) => json_scalar(*k, words),
        S::Vector(k, n) => (0..*n).map(|_| json_scalar(*k, words)).collect(),
        S::Matrix(k, r, c) => (0..*r)
            .map(|_| {
                (0..*c)
                    .map(|_| json_scalar(*k, words))
                    .collect::<serde_json::Value>()
            })
            .collect(),
        S::MatrixColumns(k, r, c) => {
            // Stored column by column, shown row by row.
            let (r, c) = (*r as usize, *c as usize);
            let cols: Vec<serde_json::Value> = (0..r * c).map(|_| json_scalar(*k, words)).collect();
            (0..r)
                .map(|i| {
                    (0..c)
                        .map(|j| cols[j * r + i].clone())
                        .collect::<serde_json::Value>()
                })
                .collect()
        }
        S::Array(e, n) => (0..*n).map(|_| json_value(e, words)).collect(),
        S::Struct(f) => {
            let mut obj = serde_json::Map::new();
            for (name, s) in f {
                let v = json_value(s, words);
                if !matches!(s, S::Pad(_)) {
                    obj.insert(name.clone(), v);
                }
            }
            serde_json::Value::Object(obj)
        }
        S::Pad(n) => {
            for _ in 0..*n {
                words.next();
            }
            serde_json::Value::Null
        }
    }
}

/// Compiles a run's shader, reporting diagnostics rendered against its source.
pub fn compile_run(run: &Run, opt: OptLevel) -> Result<(Library, SourceMap), RunError> {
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
        defines: run
            .spec
            .defines
            .iter()
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect(),
        array_sizes: run.spec.array_sizes(),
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

/// The pipeline a run describes, with defaults from the library: the only ray-generation entry,
/// every miss entry in source order, one hit group per closest-hit entry in source order.
pub fn pipeline_desc(run: &Run, lib: &Library) -> Result<PipelineDesc, RunError> {
    let of = |s: Stage| -> Vec<String> {
        lib.reflection
            .entries
            .iter()
            .filter(|e| e.stage == s)
            .map(|e| e.name.clone())
            .collect()
    };
    let p = run.spec.pipeline.clone().unwrap_or_default();
    let raygen = match p.raygen {
        Some(r) => r,
        None => {
            let mut rg = of(Stage::RayGeneration);
            if rg.is_empty() {
                rg = of(Stage::Compute);
            }
            match rg.as_slice() {
                [one] => one.clone(),
                [] => {
                    return Err(RunError::RunFile(format!(
                        "{}: no raygeneration or compute shader to run",
                        run.shader_path.display()
                    )))
                }
                _ => {
                    return Err(RunError::RunFile(format!(
                        "{}: several shaders could run ({}); name one in [pipeline] raygen",
                        run.shader_path.display(),
                        rg.join(", ")
                    )))
                }
            }
        }
    };
    if lib
        .reflection
        .entry(&raygen)
        .is_some_and(|e| e.stage == Stage::Compute)
    {
        // A compute dispatch has no shader tables.
        return Ok(PipelineDesc {
            raygen,
            miss: Vec::new(),
            hit_groups: Vec::new(),
            callables: Vec::new(),
            max_recursion_depth: 0,
            max_payload_size: None,
            max_attribute_size: None,
        });
    }
    let records = |list: Option<Vec<runfile::RecordSpec>>, stage: Stage, key: &str| {
        let list = list.unwrap_or_else(|| {
            of(stage)
                .into_iter()
                .map(runfile::RecordSpec::Name)
                .collect()
        });
        list.into_iter()
            .enumerate()
            .map(|(i, r)| {
                Ok(Some(match r {
                    runfile::RecordSpec::Name(n) => dxr_runtime::ShaderRecord::from(n),
                    runfile::RecordSpec::Record(t) => {
                        let mut local = Vec::new();
                        for (name, v) in t.local.iter().flatten() {
                            let words = runfile::value_words(v).map_err(|e| {
                                RunError::RunFile(format!(
                                    "[pipeline] {key}[{i}].local.{name}: {e}"
                                ))
                            })?;
                            local.push((name.clone(), words));
                        }
                        dxr_runtime::ShaderRecord {
                            shader: t.shader,
                            local,
                        }
                    }
                }))
            })
            .collect::<Result<Vec<_>, RunError>>()
    };
    let miss = records(p.miss, Stage::Miss, "miss")?;
    let hit_groups = match p.hit_groups {
        Some(h) => h
            .into_iter()
            .enumerate()
            .map(|(i, h)| {
                let mut local = Vec::new();
                for (name, v) in h.local.iter().flatten() {
                    let words = runfile::value_words(v).map_err(|e| {
                        RunError::RunFile(format!("[pipeline] hit_groups[{i}].local.{name}: {e}"))
                    })?;
                    local.push((name.clone(), words));
                }
                Ok(Some(HitGroupDesc {
                    closest_hit: h.closest_hit,
                    any_hit: h.any_hit,
                    intersection: h.intersection,
                    local,
                }))
            })
            .collect::<Result<Vec<_>, RunError>>()?,
        // Hit-group subobjects of the library, in declaration order.
        None if lib
            .reflection
            .subobjects
            .iter()
            .any(|s| s.kind.ends_with("HitGroup")) =>
        {
            let name = |s: &dxr_abi::Subobject, i: usize| match s.args.get(i) {
                Some(dxr_abi::SubobjectArg::Str(n)) if !n.is_empty() => Some(n.clone()),
                _ => None,
            };
            lib.reflection
                .subobjects
                .iter()
                .filter(|s| s.kind.ends_with("HitGroup"))
                .map(|s| {
                    Some(HitGroupDesc {
                        any_hit: name(s, 0),
                        closest_hit: name(s, 1),
                        intersection: name(s, 2),
                        ..Default::default()
                    })
                })
                .collect()
        }
        None => {
            let (ch, ah, is) = (
                of(Stage::ClosestHit),
                of(Stage::AnyHit),
                of(Stage::Intersection),
            );
            if ch.len() <= 1 && ah.len() <= 1 && is.len() <= 1 {
                // One of each at most: one hit group with all of them.
                let g = HitGroupDesc {
                    closest_hit: ch.into_iter().next(),
                    any_hit: ah.into_iter().next(),
                    intersection: is.into_iter().next(),
                    ..Default::default()
                };
                vec![Some(g)]
            } else {
                ch.into_iter()
                    .map(|n| {
                        Some(HitGroupDesc {
                            closest_hit: Some(n),
                            ..Default::default()
                        })
                    })
                    .collect()
            }
        }
    };
    let callables = records(p.callables, Stage::Callable, "callables")?;
    // The library's own subobjects give the configs the run file leaves out.
    let subobject = |kind: &str| lib.reflection.subobjects.iter().find(|s| s.kind == kind);
    let int = |s: &dxr_abi::Subobject, i: usize| match s.args.get(i) {
        Some(dxr_abi::SubobjectArg::Int(v)) => u32::try_from(*v).ok(),
        _ => None,
    };
    let shader_config = subobject("RaytracingShaderConfig");
    let pipeline_config =
        subobject("RaytracingPipelineConfig").or_else(|| subobject("RaytracingPipelineConfig1"));
    Ok(PipelineDesc {
        raygen,
        miss,
        hit_groups,
        callables,
        max_recursion_depth: p
            .max_recursion_depth
            .or_else(|| pipeline_config.and_then(|s| int(s, 0)))
            .unwrap_or(1),
        max_payload_size: p
            .max_payload_size
            .or_else(|| shader_config.and_then(|s| int(s, 0))),
        max_attribute_size: p
            .max_attribute_size
            .or_else(|| shader_config.and_then(|s| int(s, 1))),
    })
}

/// The mesh a run's scene describes.
pub fn scene_mesh(run: &Run) -> Result<TriangleMesh, RunError> {
    scene_mesh_full(run).map(|(m, _)| m)
}

/// The mesh a run's scene describes, with its attributes and materials.
pub fn scene_mesh_full(run: &Run) -> Result<(TriangleMesh, MeshAttributes), RunError> {
    let s = run.spec.scene.clone().unwrap_or_default();
    if let Some(f) = &s.file {
        return mesh::load_full(&run.base_dir.join(f))
            .map_err(|e| RunError::RunFile(format!("[scene] file: {e}")));
    }
    scene_inline_mesh(&s).map(|m| (m, MeshAttributes::default()))
}

fn scene_inline_mesh(s: &runfile::SceneSpec) -> Result<TriangleMesh, RunError> {
    let s = s.clone();
    match (s.geometry.as_deref(), s.positions, s.indices) {
        (Some("default") | None, None, None) => Ok(default_scene()),
        (None, Some(positions), Some(indices)) => Ok(TriangleMesh { positions, indices }),
        (Some(g), None, None) => Err(RunError::RunFile(format!(
            "[scene] geometry = \"{g}\": only \"default\" or inline `positions` and `indices` are supported"
        ))),
        _ => Err(RunError::RunFile(
            "[scene] needs either geometry = \"default\" or both `positions` and `indices`".into(),
        )),
    }
}

fn instance_flags(flags: &[String]) -> Result<u32, RunError> {
    let mut out = 0;
    for f in flags {
        out |= match f.as_str() {
            "cull_disable" => 0x1,
            "front_ccw" => 0x2,
            "force_opaque" => 0x4,
            "force_non_opaque" => 0x8,
            other => {
                return Err(RunError::RunFile(format!(
                    "[[scene.instance]] flags: unknown flag \"{other}\" (cull_disable, front_ccw, force_opaque, force_non_opaque)"
                )))
            }
        };
    }
    Ok(out)
}

/// The acceleration structure a run describes: `[[scene.blas]]` and `[[scene.instance]]`, or the
/// single mesh of [`scene_mesh`] as one identity instance.
pub fn scene_accel(run: &Run) -> Result<AccelerationStructure, RunError> {
    scene_accel_full(run).map(|(a, _)| a)
}

/// [`scene_accel`] with the scene data shaders can read (`scene = "…"` buffers).
pub fn scene_accel_full(run: &Run) -> Result<(AccelerationStructure, SceneData), RunError> {
    let s = run.spec.scene.clone().unwrap_or_default();
    let mut data = SceneData::default();
    if s.instance.is_empty() {
        let (mesh, attrs) = scene_mesh_full(run)?;
        data.add_triangles(&mesh, &attrs);
        data.instance_geometry.push(0);
        let a = AccelerationStructure::from_mesh(&mesh)
            .map_err(|e| RunError::RunFile(format!("scene: {e}")))?;
        return Ok((a, data));
    }
    let mut blases = std::collections::HashMap::new();
    for b in &s.blas {
        let mut geometries = Vec::new();
        let first_record = data.geometries.len() as u32;
        for (gi, g) in b.geometry.iter().enumerate() {
            let where_ = format!("[[scene.blas]] \"{}\" geometry {gi}", b.name);
            let mut tri = |m: TriangleMesh, attrs: MeshAttributes| {
                data.add_triangles(&m, &attrs);
                dxr_scene::TriangleBlas::build(&m)
                    .map(dxr_scene::Geometry::Triangles)
                    .map_err(|e| RunError::RunFile(format!("{where_}: {e}")))
            };
            let geometry = match (&g.positions, &g.indices, &g.aabbs, g.default) {
                _ if g.file.is_some() => {
                    let f = g.file.as_deref().unwrap_or_default();
                    let (m, attrs) = mesh::load_full(&run.base_dir.join(f))
                        .map_err(|e| RunError::RunFile(format!("{where_}: {e}")))?;
                    tri(m, attrs)?
                }
                (Some(p), Some(i), None, false) => tri(
                    TriangleMesh {
                        positions: p.clone(),
                        indices: i.clone(),
                    },
                    MeshAttributes::default(),
                )?,
                // Non-indexed: consecutive position triples are triangles.
                (Some(p), None, None, false) => {
                    if p.len() % 3 != 0 {
                        return Err(RunError::RunFile(format!(
                            "{where_}: non-indexed `positions` need a multiple of 3 vertices, got {}",
                            p.len()
                        )));
                    }
                    let n = p.len() as u32 / 3;
                    tri(
                        TriangleMesh {
                            positions: p.clone(),
                            indices: (0..n).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect(),
                        },
                        MeshAttributes::default(),
                    )?
                }
                (None, None, None, true) => tri(default_scene(), MeshAttributes::default())?,
                (None, None, Some(a), false) => {
                    data.add_procedural();
                    dxr_scene::Geometry::Aabbs(dxr_scene::AabbBlas::build(a))
                }
                _ => {
                    return Err(RunError::RunFile(format!(
                        "{where_}: give `positions` (with `indices`, or non-indexed), or `aabbs`, or `default = true`"
                    )))
                }
            };
            geometries.push(dxr_scene::BlasGeometry {
                geometry,
                opaque: g.opaque,
                no_duplicate_anyhit: g.no_duplicate_anyhit,
            });
        }
        blases.insert(
            b.name.clone(),
            (Arc::new(dxr_scene::Blas { geometries }), first_record),
        );
    }
    let mut instances = Vec::new();
    for (i, inst) in s.instance.iter().enumerate() {
        let (blas, record) = match inst.blas.as_deref() {
            None => (None, u32::MAX),
            Some(name) => {
                let (b, r) = blases.get(name).cloned().ok_or_else(|| {
                    RunError::RunFile(format!(
                        "[[scene.instance]] {i}: no [[scene.blas]] named \"{name}\""
                    ))
                })?;
                (Some(b), r)
            }
        };
        data.instance_geometry.push(record);
        let mut transform = inst.transform.unwrap_or(dxr_scene::IDENTITY);
        if let Some(t) = inst.translate {
            for r in 0..3 {
                transform[r][3] += t[r];
            }
        }
        instances.push(dxr_scene::Instance {
            transform,
            id: inst.id.unwrap_or(i as u32) & 0xFF_FFFF,
            mask: inst.mask.unwrap_or(0xFF) & 0xFF,
            contribution: inst.contribution.unwrap_or(0) & 0xFF_FFFF,
            flags: instance_flags(&inst.flags)?,
            blas,
        });
    }
    Ok((AccelerationStructure::from_instances(instances), data))
}

fn wants_scene_data(run: &Run) -> bool {
    run.spec.buffers.values().any(|b| b.scene.is_some())
}

/// Compiles, builds the scene, binds everything and dispatches.
pub fn render(run: &Run, opts: &RenderOptions) -> Result<Rendered, RunError> {
    let (lib, sources) = compile_run(run, opts.opt_level)?;
    let warnings = render_diagnostics(&sources, &lib.warnings);
    let desc = pipeline_desc(run, &lib)?;
    let pipeline =
        Pipeline::new(lib.reflection.clone(), lib.code(), &desc).map_err(RunError::Runtime)?;
    let d = run.spec.dispatch.clone().unwrap_or_default();
    let launch = lib.reflection.entry(&desc.raygen);
    let compute = launch.is_some_and(|e| e.stage == Stage::Compute);
    let numthreads = launch.map_or([1, 1, 1], |e| e.numthreads);
    // A compute dispatch counts thread groups; one group unless told otherwise.
    let fallback = if compute { 1 } else { 512 };
    let [width, height, depth] = match opts.dispatch {
        Some(g) => g,
        None => [
            opts.width.or(d.width).unwrap_or(fallback),
            opts.height.or(d.height).unwrap_or(fallback),
            d.depth.unwrap_or(1),
        ],
    };
    if width == 0 || height == 0 || depth == 0 {
        return Err(RunError::RunFile(
            "the dispatch size must be at least 1×1×1".into(),
        ));
    }
    // The thread grid: what textures and default buffer sizes follow.
    let grid = [
        width as u64 * numthreads[0] as u64,
        height as u64 * numthreads[1] as u64,
        depth as u64 * numthreads[2] as u64,
    ];
    let threads_total = grid.iter().product::<u64>();

    let mut bindings = Bindings::new(&pipeline);
    let layout = bindings.layout().to_vec();
    let first_of = |pred: &dyn Fn(&BindingKind) -> bool| {
        layout
            .iter()
            .find(|b| pred(&b.kind))
            .map(|b| b.name.clone())
    };

    // Scene → the acceleration structure binding.
    let t_load = Instant::now();
    let gltf = run
        .spec
        .scene
        .as_ref()
        .and_then(|s| s.file.as_deref())
        .filter(|f| {
            let f = f.to_lowercase();
            f.ends_with(".gltf") || f.ends_with(".glb")
        });
    let single = gltf.is_none()
        && run
            .spec
            .scene
            .as_ref()
            .is_none_or(|s| s.instance.is_empty());
    // `--dispatch` without a [scene]: an empty acceleration structure, every ray misses.
    let empty = opts.dispatch.is_some() && run.spec.scene.is_none();
    let mut load_time = std::time::Duration::ZERO;
    let mut t_bvh = Instant::now();
    let (accel, scene_data) = if empty {
        (
            AccelerationStructure::from_instances(Vec::new()),
            SceneData::default(),
        )
    } else if single {
        let (mesh, attrs) = scene_mesh_full(run)?;
        load_time = t_load.elapsed();
        t_bvh = Instant::now();
        let a = AccelerationStructure::from_mesh(&mesh)
            .map_err(|e| RunError::RunFile(format!("scene: {e}")))?;
        // Scene buffers only when a shader binding asks for them (they copy every vertex).
        let mut data = SceneData::default();
        if wants_scene_data(run) {
            data.add_triangles(&mesh, &attrs);
            data.instance_geometry.push(0);
        }
        (a, data)
    } else if let Some(f) = gltf {
        let (instances, data) = mesh::load_gltf(&run.base_dir.join(f))
            .map_err(|e| RunError::RunFile(format!("[scene] file: {e}")))?;
        load_time = t_load.elapsed();
        t_bvh = Instant::now();
        (AccelerationStructure::from_instances(instances), data)
    } else {
        scene_accel_full(run)?
    };
    let bounds = accel.tlas().bounds();
    let bvh_time = t_bvh.elapsed();
    let scene = run.spec.scene.clone().unwrap_or_default();
    let accel_name = scene
        .accel
        .or_else(|| first_of(&|k| matches!(k, BindingKind::AccelerationStructure)));
    if let Some(name) = &accel_name {
        bindings
            .bind(name, Resource::AccelerationStructure(Arc::new(accel)))
            .map_err(|e| RunError::RunFile(format!("[scene] accel: {e}")))?;
    }

    // Output texture, as large as the thread grid.
    let out = run.spec.output.clone().unwrap_or_default();
    let tex_name = out
        .texture
        .clone()
        .or_else(|| first_of(&|k| matches!(k, BindingKind::RwTexture2D { .. })));
    if tex_name.is_none() && opts.dispatch.is_none() && !compute {
        return Err(RunError::RunFile(
            "the shader declares no RWTexture2D to render into (use --dispatch to run it for its buffers)"
                .into(),
        ));
    }
    if let Some(tex_name) = &tex_name {
        let texel = match layout.iter().find(|b| &b.name == tex_name).map(|b| &b.kind) {
            Some(BindingKind::RwTexture2D { texel }) => *texel,
            _ => {
                return Err(RunError::RunFile(format!(
                    "[output] texture = \"{tex_name}\": the shader declares no RWTexture2D of that name"
                )))
            }
        };
        let (tw, th) = (grid[0].min(1 << 16) as u32, grid[1].min(1 << 16) as u32);
        bindings
            .bind(tex_name, Resource::Texture2D(Texture::new(tw, th, texel)))
            .map_err(RunError::Runtime)?;
    }

    // Camera → named cbuffer fields.
    let mut cam = run.spec.camera.clone().unwrap_or_else(default_camera);
    if cam.auto {
        if let Some((lo, hi)) = bounds {
            frame(
                &mut cam,
                Vec3::from_array(lo),
                Vec3::from_array(hi),
                width as f32 / height as f32,
            );
        }
    }
    let fields = cam.fields.clone().unwrap_or_default();
    let has_field = |n: &str| {
        layout.iter().any(|b| match &b.kind {
            BindingKind::ConstantBuffer { fields, .. } => fields.iter().any(|f| f.name == n),
            _ => false,
        })
    };
    let aspect = width as f32 / height as f32;
    let (near, far) = (cam.near.unwrap_or(0.01), cam.far.unwrap_or(1000.0));
    if !(cam.vfov > 0.0 && cam.vfov < 180.0 && near > 0.0 && far > near) {
        return Err(RunError::RunFile(format!(
            "[camera]: vfov must lie in (0, 180) degrees and 0 < near < far (vfov {}, near {near}, far {far})",
            cam.vfov
        )));
    }
    let (u, v, w) = camera_basis(&cam, aspect);
    let field_words = |n: &str| {
        layout.iter().find_map(|b| match &b.kind {
            BindingKind::ConstantBuffer { fields, .. } => {
                fields.iter().find(|f| f.name == n).map(|f| f.words())
            }
            _ => None,
        })
    };
    let p = cam.position;
    // A float4 position gets w = 1.
    let position = if fields
        .position
        .as_deref()
        .or(Some("wsCamPos"))
        .and_then(field_words)
        == Some(4)
    {
        vec![p[0], p[1], p[2], 1.0]
    } else {
        p.to_vec()
    };
    let ivp = inverse_view_projection(&cam, aspect).to_vec();
    // A field named in [camera] fields must exist; the default names are filled when declared.
    for (named, default, value) in [
        (&fields.position, "wsCamPos", position),
        (&fields.u, "wsCamU", u.to_array().to_vec()),
        (&fields.v, "wsCamV", v.to_array().to_vec()),
        (&fields.w, "wsCamW", w.to_array().to_vec()),
        (&fields.inverse_view_projection, "projectionToWorld", ivp),
    ] {
        let field = named.as_deref().unwrap_or(default);
        if named.is_some() || has_field(field) {
            bindings
                .set_field_f32(field, &value)
                .map_err(|e| RunError::RunFile(format!("[camera] fields: {e}")))?;
        }
    }
    // Other cbuffer values.
    for (name, value) in &run.spec.cbuffer {
        let scalar = layout.iter().find_map(|b| match &b.kind {
            BindingKind::ConstantBuffer { fields, .. } => {
                fields.iter().find(|f| &f.name == name).map(|f| f.ty.scalar)
            }
            _ => None,
        });
        // Each value is converted to the field's scalar type (`scale = 3` into a float field is
        // 3.0); 64-bit fields take two words a value.
        let words = match scalar {
            Some(k) if k.words() == 2 => runfile::value_numbers(value)
                .and_then(|nums| encode_elements(&[k, dxr_runtime::ElemScalar::High], &nums)),
            Some(k) => runfile::value_numbers(value).and_then(|nums| encode_elements(&[k], &nums)),
            None => runfile::value_words(value),
        }
        .map_err(|e| RunError::RunFile(format!("[cbuffer] {name}: {e}")))?;
        bindings
            .set_field(name, &words)
            .map_err(|e| RunError::RunFile(format!("[cbuffer] {name}: {e}")))?;
    }

    for (name, _) in &opts.buffer_counts {
        let writable = layout.iter().any(|b| {
            &b.name == name
                && matches!(
                    b.kind,
                    BindingKind::Buffer { writable: true, .. }
                        | BindingKind::ByteAddressBuffer { writable: true }
                )
        });
        if !writable {
            return Err(RunError::RunFile(format!(
                "--buffer {name}: the shader declares no writable buffer of that name"
            )));
        }
    }
    let rw_count = |name: &str| {
        opts.buffer_counts
            .iter()
            .find(|(n, _)| n == name)
            .map_or(threads_total, |(_, c)| *c as u64)
    };
    bind_resources(run, &mut bindings, &layout, &scene_data, &rw_count)?;

    let stats = dxr_runtime::dispatch(
        &pipeline,
        &mut bindings,
        [width, height, depth],
        &DispatchOptions {
            threads: opts.threads,
            progress: opts.progress.clone(),
            print_limit: opts
                .print_limit
                .unwrap_or(DispatchOptions::default().print_limit),
            print_filter: opts.print_filter,
            trace: opts.trace,
            loop_limit: opts
                .loop_limit
                .unwrap_or(DispatchOptions::default().loop_limit),
            ..Default::default()
        },
    )
    .map_err(|mut e| {
        // A fault the runtime can place in the source: name the file and line.
        if let dxr_runtime::RuntimeError::Shader {
            message,
            source: Some(at),
            ..
        } = &mut e
        {
            if (at.file as usize) < sources.len() {
                let (name, lc) = sources.presumed(dxr_diag::FileId(at.file), at.offset);
                *message = format!("{message}\n  --> {name}:{}:{}", lc.line, lc.column);
            }
        }
        RunError::Runtime(e)
    })?;
    let mut counters = Vec::new();
    let mut buffers = Vec::new();
    for b in &layout {
        match &b.kind {
            BindingKind::Buffer {
                shape,
                writable: true,
                ..
            } => {
                if let Some(w) = bindings.buffer(&b.name) {
                    buffers.push(BufferDump {
                        name: b.name.clone(),
                        words: w.to_vec(),
                        shape: shape.clone(),
                    });
                }
                if let Some(c) = bindings.counter(&b.name) {
                    counters.push((b.name.clone(), c));
                }
            }
            BindingKind::ByteAddressBuffer { writable: true } => {
                if let Some(w) = bindings.buffer(&b.name) {
                    buffers.push(BufferDump {
                        name: b.name.clone(),
                        words: w.to_vec(),
                        shape: dxr_abi::ElemShape::Scalar(dxr_runtime::ElemScalar::Uint),
                    });
                }
            }
            _ => {}
        }
    }
    let image = tex_name.as_ref().and_then(|n| bindings.take_texture(n));
    Ok(Rendered {
        image,
        timings: PhaseTimings {
            preprocess: lib.timings.preprocess,
            load: load_time,
            parse: lib.timings.parse,
            check: lib.timings.check,
            jit: lib.timings.jit,
            bvh: bvh_time,
            dispatch: stats.time,
        },
        stats,
        output_file: out.file.map(|f| run.base_dir.join(f)),
        warnings,
        buffers,
        counters,
    })
}

fn address_mode(s: &str, key: &str) -> Result<dxr_runtime::AddressMode, RunError> {
    use dxr_runtime::AddressMode as A;
    Ok(match s {
        "wrap" => A::Wrap,
        "clamp" => A::Clamp,
        "mirror" => A::Mirror,
        "border" => A::Border,
        other => {
            return Err(RunError::RunFile(format!(
            "{key} address = \"{other}\": expected \"wrap\", \"clamp\", \"mirror\" or \"border\""
        )))
        }
    })
}

/// Binds `[buffers]`, `[textures]` and `[samplers]` from the run file; other buffers the shader
/// declares get one zero element and other samplers the default, so every resource exists.
/// Moves the camera back along its view direction until a bounding box fills the view.
fn frame(cam: &mut CameraSpec, lo: Vec3, hi: Vec3, aspect: f32) {
    let center = (lo + hi) * 0.5;
    let radius = ((hi - lo) * 0.5).length().max(1e-6);
    let mut dir = Vec3::from_array(cam.position) - Vec3::from_array(cam.look_at);
    if dir.length_squared() == 0.0 {
        dir = Vec3::new(0.0, 0.0, -1.0);
    }
    let half = (cam.vfov.to_radians() * 0.5)
        .tan()
        .min((cam.vfov.to_radians() * 0.5).tan() * aspect)
        .atan();
    let dist = radius / half.sin().max(1e-6);
    cam.look_at = center.to_array();
    cam.position = (center + dir.normalize() * dist).to_array();
}

/// Whether a run-file key names `b` by its explicit register: `t0`, `t0, space1` or
/// `register(u2, space1)` (space 0 when not written).
fn names_register(key: &str, b: &dxr_abi::Binding) -> bool {
    let Some(r) = &b.register else {
        return false;
    };
    let k: String = key
        .chars()
        .filter(|c| !c.is_whitespace())
        .collect::<String>()
        .to_lowercase();
    let k = k
        .strip_prefix("register(")
        .and_then(|k| k.strip_suffix(')'))
        .unwrap_or(&k);
    let (reg, space) = match k.split_once(',') {
        Some((reg, sp)) => match sp.strip_prefix("space").and_then(|n| n.parse::<u32>().ok()) {
            Some(n) => (reg, n),
            None => return false,
        },
        None => (k, 0),
    };
    let mut chars = reg.chars();
    let class = chars.next();
    let index = chars.as_str().parse::<u32>().ok();
    class == Some(r.class) && index == Some(r.index) && space == r.space
}

/// The run-file entry for a binding: by its HLSL name, else by its register.
fn lookup<'a, T>(
    map: &'a std::collections::BTreeMap<String, T>,
    b: &dxr_abi::Binding,
) -> Option<&'a T> {
    map.get(&b.name).or_else(|| {
        map.iter()
            .find(|(k, _)| names_register(k, b))
            .map(|(_, v)| v)
    })
}

fn bind_resources(
    run: &Run,
    bindings: &mut Bindings,
    layout: &[dxr_abi::Binding],
    scene: &SceneData,
    rw_count: &dyn Fn(&str) -> u64,
) -> Result<(), RunError> {
    let spec = &run.spec;
    for name in spec
        .buffers
        .keys()
        .chain(spec.textures.keys())
        .chain(spec.samplers.keys())
    {
        if !layout
            .iter()
            .any(|b| &b.name == name || names_register(name, b))
        {
            let names: Vec<&str> = layout.iter().map(|b| b.name.as_str()).collect();
            return Err(RunError::RunFile(format!(
                "the run file binds `{name}`, which the shader does not declare (it declares: {}; a key may also be an explicit register such as \"t0, space1\")",
                names.join(", ")
            )));
        }
    }
    for b in layout {
        let key = |section: &str| format!("[{section}.{}]", b.name);
        let raw = (4, (vec![dxr_runtime::ElemScalar::Uint], vec![0]));
        let (buffer, writable) = match &b.kind {
            BindingKind::Buffer {
                stride,
                words,
                writable,
                shape,
                ..
            } => (
                Some((*stride, (words.clone(), shape.memory_order()))),
                *writable,
            ),
            BindingKind::ByteAddressBuffer { writable } => (Some(raw), *writable),
            _ => (None, false),
        };
        if let Some((stride, (kinds, order))) = buffer {
            let kinds = Kinds {
                words: kinds,
                order,
            };
            let spec_b = lookup(&spec.buffers, b);
            if let Some(s) = spec_b {
                let given = [
                    s.data.is_some(),
                    s.count.is_some(),
                    s.scene.is_some(),
                    s.file.is_some(),
                ];
                if given.iter().filter(|g| **g).count() > 1 {
                    return Err(RunError::RunFile(format!(
                        "{}: give one of `data`, `count`, `scene` and `file`",
                        key("buffers")
                    )));
                }
            }
            let data = match spec_b {
                Some(runfile::BufferSpec {
                    scene: Some(what), ..
                }) => scene_words(
                    what,
                    scene,
                    // Byte-address buffers take any layout.
                    if matches!(b.kind, BindingKind::ByteAddressBuffer { .. }) {
                        0
                    } else {
                        stride
                    },
                )
                .map_err(|e| RunError::RunFile(format!("{}: {e}", key("buffers"))))?,
                Some(runfile::BufferSpec {
                    file: Some(f),
                    data: None,
                    count: None,
                    ..
                }) => buffer_file(&run.base_dir.join(f), stride, &kinds)
                    .map_err(|e| RunError::RunFile(format!("{}: {e}", key("buffers"))))?,
                Some(s) => buffer_words(s, stride, &kinds)
                    .map_err(|e| RunError::RunFile(format!("{}: {e}", key("buffers"))))?,
                // Unfilled writable buffers: one element per thread (or `--buffer`'s count);
                // read-only ones: one zero element.
                None if writable => {
                    let words = rw_count(&b.name) * (stride as u64).div_ceil(4);
                    if words > 1 << 28 {
                        return Err(RunError::RunFile(format!(
                            "{}: {words} words is too large a default; give a size with --buffer {}=COUNT or [buffers.{}] count",
                            key("buffers"), b.name, b.name
                        )));
                    }
                    vec![0; words as usize]
                }
                None => vec![0; (stride as usize).div_ceil(4)],
            };
            bindings
                .bind(&b.name, Resource::Buffer(data))
                .map_err(|e| RunError::RunFile(format!("{}: {e}", key("buffers"))))?;
            if let Some(c) = spec_b.and_then(|s| s.counter) {
                bindings
                    .set_counter(&b.name, c)
                    .map_err(|e| RunError::RunFile(format!("{}: {e}", key("buffers"))))?;
            }
            continue;
        }
        match &b.kind {
            BindingKind::Sampler => {
                let s = lookup(&spec.samplers, b).cloned().unwrap_or_default();
                let filter = match s.filter.as_deref().unwrap_or("linear") {
                    "linear" => dxr_runtime::Filter::Linear,
                    "point" => dxr_runtime::Filter::Point,
                    other => {
                        return Err(RunError::RunFile(format!(
                            "{} filter = \"{other}\": expected \"point\" or \"linear\"",
                            key("samplers")
                        )))
                    }
                };
                let both = s.address.as_deref().unwrap_or("wrap");
                let sampler = dxr_runtime::Sampler {
                    filter,
                    address_u: address_mode(
                        s.address_u.as_deref().unwrap_or(both),
                        &key("samplers"),
                    )?,
                    address_v: address_mode(
                        s.address_v.as_deref().unwrap_or(both),
                        &key("samplers"),
                    )?,
                };
                bindings
                    .bind(&b.name, Resource::Sampler(sampler))
                    .map_err(RunError::Runtime)?;
            }
            BindingKind::Texture {
                texel,
                writable: true,
                ..
            } if lookup(&spec.textures, b).is_none() => {
                // A writable texture the run file does not size: one zero texel.
                bindings
                    .bind(&b.name, Resource::Texture2D(Texture::new(1, 1, *texel)))
                    .map_err(|e| RunError::RunFile(format!("{}: {e}", key("textures"))))?;
            }
            BindingKind::Texture2D { texel } | BindingKind::Texture { texel, .. } => {
                let Some(t) = lookup(&spec.textures, b) else {
                    continue;
                };
                let tex = load_texture(run, t, *texel)
                    .map_err(|e| RunError::RunFile(format!("{}: {e}", key("textures"))))?;
                bindings
                    .bind(&b.name, Resource::Texture2D(tex))
                    .map_err(|e| RunError::RunFile(format!("{}: {e}", key("textures"))))?;
            }
            _ => {}
        }
    }
    Ok(())
}

/// A scene mesh's positions (float3 words) or indices (uint3 words).
fn scene_words(what: &str, scene: &SceneData, stride: u32) -> Result<Vec<u32>, String> {
    let (words, per) = scene.words(what)?;
    if stride != 0 && stride != per * 4 {
        return Err(format!(
            "scene = \"{what}\" has {}-byte elements, but the shader's have {stride} bytes",
            per * 4
        ));
    }
    Ok(words)
}

/// A buffer's contents from a file: JSON numbers (nested arrays flattened) or raw words.
fn buffer_file(path: &Path, stride: u32, kinds: &Kinds) -> Result<Vec<u32>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("file = \"{}\": {e}", path.display()))?;
    let words: Vec<u32> = if path.extension().is_some_and(|e| e == "json") {
        let v: serde_json::Value = serde_json::from_slice(&bytes)
            .map_err(|e| format!("file = \"{}\": {e}", path.display()))?;
        let mut flat = Vec::new();
        fn walk(v: &serde_json::Value, out: &mut Vec<serde_json::Number>) -> Result<(), String> {
            match v {
                serde_json::Value::Number(n) => out.push(n.clone()),
                serde_json::Value::Array(a) => {
                    for x in a {
                        walk(x, out)?;
                    }
                }
                serde_json::Value::Bool(b) => out.push((*b as u32).into()),
                other => {
                    return Err(format!(
                        "expected numbers or arrays of numbers, found {other}"
                    ))
                }
            }
            Ok(())
        }
        walk(&v, &mut flat)?;
        let nums: Vec<(f64, Option<i128>)> = flat
            .iter()
            .map(|n| {
                let int = n
                    .as_i64()
                    .map(|i| i as i128)
                    .or_else(|| n.as_u64().map(|u| u as i128));
                (n.as_f64().unwrap_or(0.0), int)
            })
            .collect();
        element_words(kinds, &nums)?
    } else {
        if !bytes.len().is_multiple_of(4) {
            return Err(format!(
                "file = \"{}\": {} bytes is not a whole number of 32-bit words",
                path.display(),
                bytes.len()
            ));
        }
        bytes
            .chunks_exact(4)
            .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect()
    };
    let per = (stride as usize).div_ceil(4).max(1);
    if !words.len().is_multiple_of(per) {
        return Err(format!(
            "file = \"{}\" holds {} words, not a whole number of {stride}-byte elements",
            path.display(),
            words.len()
        ));
    }
    Ok(words)
}

/// Numbers as element words: by the element's word kinds (padding filled with 0, 64-bit values
/// in two words); with no kinds, one 32-bit word each.
fn element_words(kinds: &Kinds, nums: &[(f64, Option<i128>)]) -> Result<Vec<u32>, String> {
    let order = &kinds.order;
    let kinds = &kinds.words[..];
    if kinds.is_empty() {
        // Untyped words: integers as u32/i32 bits, other numbers as f32 bits.
        return nums
            .iter()
            .enumerate()
            .map(|(i, (f, n))| match n {
                Some(n) if *n >= i32::MIN as i128 && *n <= u32::MAX as i128 => Ok(*n as u32),
                Some(_) => Err(format!("value {i} ({f}) does not fit in 32 bits")),
                None => Ok((*f as f32).to_bits()),
            })
            .collect();
    }
    // Values come in HLSL order; column-major matrices store them in another.
    if order.iter().enumerate().all(|(i, o)| i == *o) || order.is_empty() {
        return encode_elements(kinds, nums);
    }
    let mut mem = nums.to_vec();
    for (e, chunk) in nums.chunks(order.len()).enumerate() {
        if chunk.len() == order.len() {
            for (p, o) in order.iter().enumerate() {
                mem[e * order.len() + p] = chunk[*o];
            }
        }
    }
    encode_elements(kinds, &mem)
}

/// The words of one value of this kind: its bits from a number given as f64 (floats) or
/// i128 (integers, exact up to 64 bits). `None` when the number does not fit.
fn encode_value(k: dxr_runtime::ElemScalar, float: f64, int: Option<i128>) -> Option<Vec<u32>> {
    let fits = |lo: i128, hi: i128| int.filter(|i| (lo..=hi).contains(i));
    Some(match k {
        dxr_runtime::ElemScalar::Float => vec![(float as f32).to_bits()],
        dxr_runtime::ElemScalar::Double => {
            let b = float.to_bits();
            vec![b as u32, (b >> 32) as u32]
        }
        dxr_runtime::ElemScalar::Int64 | dxr_runtime::ElemScalar::Uint64 => {
            let i = fits(i64::MIN as i128, u64::MAX as i128)? as u64;
            vec![i as u32, (i >> 32) as u32]
        }
        dxr_runtime::ElemScalar::High | dxr_runtime::ElemScalar::Pad => vec![],
        _ => vec![fits(i32::MIN as i128, u32::MAX as i128)? as u32],
    })
}

/// Encodes numbers as the words of elements whose word kinds are `kinds`, one number per
/// value: padding words become 0 and take no number, a 64-bit value takes two words. Each
/// number comes as (f64, exact integer if it is one). The numbers must fill whole elements.
fn encode_elements(
    kinds: &[dxr_runtime::ElemScalar],
    numbers: &[(f64, Option<i128>)],
) -> Result<Vec<u32>, String> {
    let per_elem = kinds
        .iter()
        .filter(|k| {
            !matches!(
                k,
                dxr_runtime::ElemScalar::High | dxr_runtime::ElemScalar::Pad
            )
        })
        .count();
    if per_elem == 0 {
        return Ok(Vec::new());
    }
    if !numbers.len().is_multiple_of(per_elem) {
        return Err(format!(
            "{} values do not make whole elements ({per_elem} values each)",
            numbers.len()
        ));
    }
    let mut out = Vec::new();
    let mut it = numbers.iter().enumerate();
    for _ in 0..numbers.len() / per_elem {
        for k in kinds {
            match k {
                dxr_runtime::ElemScalar::High => {}
                dxr_runtime::ElemScalar::Pad => out.push(0),
                k => {
                    let (i, (f, n)) = it.next().ok_or("values ran out")?;
                    let w = encode_value(*k, *f, *n)
                        .ok_or_else(|| format!("value {i} ({f}) does not fit a {}", k.hlsl()))?;
                    out.extend(w);
                }
            }
        }
    }
    Ok(out)
}

/// A buffer element's word kinds and the HLSL-order index of each value in memory order.
struct Kinds {
    words: Vec<dxr_runtime::ElemScalar>,
    order: Vec<usize>,
}

fn buffer_words(s: &runfile::BufferSpec, stride: u32, kinds: &Kinds) -> Result<Vec<u32>, String> {
    match (&s.data, s.count) {
        (Some(values), None) => {
            let mut nums = Vec::with_capacity(values.len());
            for v in values {
                nums.extend(runfile::value_numbers(v)?);
            }
            let out = element_words(kinds, &nums)?;
            if (out.len() * 4) % stride.max(1) as usize != 0 {
                return Err(format!(
                    "{} values do not make whole {stride}-byte elements",
                    nums.len()
                ));
            }
            Ok(out)
        }
        (None, Some(n)) => Ok(vec![0; n as usize * (stride as usize).div_ceil(4)]),
        _ => Err("give either `data` or `count`".into()),
    }
}

fn srgb_decode(c: u8) -> f32 {
    let s = c as f32 / 255.0;
    if s <= 0.04045 {
        s / 12.92
    } else {
        ((s + 0.055) / 1.055).powf(2.4)
    }
}

fn load_texture(
    run: &Run,
    t: &runfile::TextureSpec,
    texel: dxr_runtime::ElemType,
) -> Result<Texture, String> {
    let n = texel.components as usize;
    let files: Vec<&String> = match (&t.file, &t.files) {
        (Some(f), None) => vec![f],
        (None, Some(fs)) => fs.iter().collect(),
        (Some(_), Some(_)) => return Err("give `file` or `files`, not both".into()),
        (None, None) => Vec::new(),
    };
    if !files.is_empty() {
        let mut tex: Option<Texture> = None;
        for (layer, file) in files.iter().enumerate() {
            let path = run.base_dir.join(file);
            let img = image::open(&path)
                .map_err(|e| format!("{}: {e}", path.display()))?
                .to_rgba8();
            let t = tex.get_or_insert_with(|| {
                Texture::with_layers(img.width(), img.height(), files.len() as u32, texel)
            });
            if (img.width(), img.height()) != (t.width, t.height) {
                return Err(format!(
                    "{}: {}×{}, but the first layer is {}×{}",
                    path.display(),
                    img.width(),
                    img.height(),
                    t.width,
                    t.height
                ));
            }
            let base = layer * (t.width * t.height) as usize;
            for (i, p) in img.pixels().enumerate() {
                for c in 0..n {
                    // Colour is sRGB-encoded in the file; alpha is linear.
                    let v = if c < 3 {
                        srgb_decode(p.0[c])
                    } else {
                        p.0[3] as f32 / 255.0
                    };
                    t.data[(base + i) * n + c] = v.to_bits();
                }
            }
        }
        return tex.ok_or_else(|| "`files` is empty".to_string());
    }
    let (Some(w), Some(h)) = (t.width, t.height) else {
        return Err("give either `file`, `files` or `width`, `height` and `data`".into());
    };
    let layers = t.layers.unwrap_or(1).max(1);
    // Without `data`: zero texels (for textures the shaders write).
    let zeros;
    let data = match &t.data {
        Some(d) => d,
        None => {
            zeros = vec![0.0; (w * h * layers) as usize * n];
            &zeros
        }
    };
    if data.len() != (w * h * layers) as usize * n {
        return Err(format!(
            "{w}×{h}×{layers} texels of {n} components need {} values, got {}",
            w * h * layers * n as u32,
            data.len()
        ));
    }
    let mut tex = Texture::with_layers(w, h, layers, texel);
    for (d, v) in tex.data.iter_mut().zip(data) {
        // Values are numbers; integer texels store them as integers.
        *d = match texel.scalar {
            dxr_runtime::ElemScalar::Float => v.to_bits(),
            dxr_runtime::ElemScalar::Int => *v as i32 as u32,
            _ => *v as u32,
        };
    }
    Ok(tex)
}

/// The sRGB transfer function for a linear value in [0, 1].
pub fn srgb_encode(x: f32) -> u8 {
    let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
    let s = if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0 + 0.5) as u8
}

/// Converts a float texture (1 to 4 components of linear colour) to 8-bit sRGB RGBA.
pub fn to_rgba8(t: &Texture) -> image::RgbaImage {
    let mut img = image::RgbaImage::new(t.width, t.height);
    for y in 0..t.height {
        for x in 0..t.width {
            let c = t.texel_f32(x, y);
            let get = |i: usize, d: f32| c.get(i).copied().unwrap_or(d);
            let (r, g, b) = if c.len() == 1 {
                (c[0], c[0], c[0])
            } else {
                (get(0, 0.0), get(1, 0.0), get(2, 0.0))
            };
            let a = get(3, 1.0);
            img.put_pixel(
                x,
                y,
                image::Rgba([
                    srgb_encode(r),
                    srgb_encode(g),
                    srgb_encode(b),
                    (a.clamp(0.0, 1.0) * 255.0 + 0.5) as u8,
                ]),
            );
        }
    }
    img
}

/// Writes a float texture as linear RGBA32F OpenEXR.
pub fn write_exr(t: &Texture, path: &Path) -> Result<(), RunError> {
    let mut img = image::Rgba32FImage::new(t.width, t.height);
    for y in 0..t.height {
        for x in 0..t.width {
            let c = t.texel_f32(x, y);
            let g = |i: usize, d: f32| c.get(i).copied().unwrap_or(d);
            let px = if c.len() == 1 {
                [c[0], c[0], c[0], 1.0]
            } else {
                [g(0, 0.0), g(1, 0.0), g(2, 0.0), g(3, 1.0)]
            };
            img.put_pixel(x, y, image::Rgba(px));
        }
    }
    img.save(path)
        .map_err(|e| RunError::Io(path.to_path_buf(), std::io::Error::other(e.to_string())))
}

/// Writes the image in the format the extension names (.png or .exr).
pub fn write_image(t: &Texture, path: &Path) -> Result<(), RunError> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("exr") => write_exr(t, path),
        _ => write_png(t, path),
    }
}

/// The result of comparing a render with a golden image.
#[derive(Debug)]
pub struct Comparison {
    /// Pixels where some channel differs by more than the tolerance.
    pub differing: u64,
    /// The largest channel difference (0–255).
    pub max_diff: u8,
    /// Where it is.
    pub at: (u32, u32),
    /// The difference image (|a − b| × 8, alpha opaque).
    pub diff: image::RgbaImage,
}

/// Compares the 8-bit sRGB encoding of a render with a golden PNG. `tolerance` is in 0–255
/// steps per channel.
pub fn compare(t: &Texture, golden: &Path, tolerance: u8) -> Result<Comparison, RunError> {
    let ours = to_rgba8(t);
    let theirs = image::open(golden)
        .map_err(|e| RunError::Io(golden.to_path_buf(), std::io::Error::other(e.to_string())))?
        .to_rgba8();
    if ours.dimensions() != theirs.dimensions() {
        return Err(RunError::RunFile(format!(
            "{}: the golden image is {}×{}, the render {}×{}",
            golden.display(),
            theirs.width(),
            theirs.height(),
            ours.width(),
            ours.height()
        )));
    }
    let mut diff = image::RgbaImage::new(ours.width(), ours.height());
    let (mut differing, mut max_diff, mut at) = (0u64, 0u8, (0, 0));
    for (x, y, a) in ours.enumerate_pixels() {
        let b = theirs.get_pixel(x, y);
        let d: Vec<u8> = (0..4).map(|i| a.0[i].abs_diff(b.0[i])).collect();
        let m = *d.iter().max().unwrap_or(&0);
        if m > tolerance {
            differing += 1;
        }
        if m > max_diff {
            max_diff = m;
            at = (x, y);
        }
        diff.put_pixel(
            x,
            y,
            image::Rgba([
                d[0].saturating_mul(8),
                d[1].saturating_mul(8),
                d[2].saturating_mul(8),
                255,
            ]),
        );
    }
    Ok(Comparison {
        differing,
        max_diff,
        at,
        diff,
    })
}

/// Writes a buffer dump: `.json` as structured JSON ([`BufferDump::to_json`]), anything else
/// as the raw little-endian words.
pub fn write_buffer(b: &BufferDump, path: &Path) -> Result<(), RunError> {
    let bytes = match path.extension().and_then(|e| e.to_str()) {
        Some("json") => format!("{}\n", b.to_json()).into_bytes(),
        _ => b.words.iter().flat_map(|w| w.to_le_bytes()).collect(),
    };
    std::fs::write(path, bytes).map_err(|e| RunError::Io(path.to_path_buf(), e))
}

/// Writes a texture as an sRGB PNG.
pub fn write_png(t: &Texture, path: &Path) -> Result<(), RunError> {
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir).map_err(|e| RunError::Io(dir.to_path_buf(), e))?;
        }
    }
    to_rgba8(t)
        .save(path)
        .map_err(|e| RunError::Io(path.to_path_buf(), std::io::Error::other(e.to_string())))
}
