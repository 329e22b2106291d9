//! The compiler's API boundary: HLSL source in, native entry points plus reflection out.
//!
//! ```
//! use dxr_compiler::{compile, Options};
//! use dxr_diag::SourceMap;
//!
//! let mut sources = SourceMap::new();
//! let file = sources.add("miss.hlsl", r#"
//!     struct Payload { float3 color; };
//!     [shader("miss")]
//!     void Miss(inout Payload p) { p.color = float3(0, 0, 1); }
//! "#);
//! let lib = compile(&mut sources, file, &Options::default()).expect("compiles");
//! assert_eq!(lib.reflection.entries[0].name, "Miss");
//! ```
//!
//! The driver does no IO: callers hand it a [`SourceMap`]. Every failure is a list of
//! diagnostics, never a panic.

use dxr_abi::{
    Binding, BindingKind, CBufferField, ElemScalar, ElemShape, ElemType, EntryPoint, Reflection,
    StructLayoutInfo,
};
use dxr_diag::{Diagnostic, FileId, Severity, SourceMap, Span};
use dxr_ir as ir;
use std::sync::Arc;
use std::time::{Duration, Instant};

pub use dxr_jit::{Backend, MathMode, OptLevel};
pub use dxr_syntax::{IncludeHandler, NoIncludes};

/// Compilation options.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Cranelift optimization level.
    pub opt_level: OptLevel,
    /// Keep the printed Cranelift IR (see [`Library::clif`]).
    pub keep_clif: bool,
    /// Keep the disassembled machine code (see [`Library::asm`]).
    pub keep_asm: bool,
    /// `-D NAME=VALUE` preprocessor definitions.
    pub defines: Vec<(String, String)>,
    /// Descriptor counts of unbounded resource arrays (`Texture2D textures[]`), by name: the
    /// array gets one binding per descriptor (`textures[0]` …); an array not named has none,
    /// so every element reads as unbound (0) and writes to it are dropped.
    pub array_sizes: Vec<(String, u32)>,
    /// A library target (`-T lib_6_x`): only `[shader("…")]` functions are entry points (see
    /// [`dxr_sema::LowerOptions::library`]).
    pub library: bool,
    /// DXC's `-enable-16bit-types` (see [`dxr_sema::LowerOptions::sixteen_bit_types`]).
    pub sixteen_bit_types: bool,
    /// The target's shader model (`-T lib_6_8`: `(6, 8)`); `None`: the newest (see
    /// [`dxr_sema::LowerOptions::shader_model`]).
    pub shader_model: Option<(u32, u32)>,
    /// How transcendentals are computed (spec/precision.md).
    pub math: MathMode,
    /// What runs the entry points: native code, or the IR interpreter (the JIT's oracle).
    pub backend: Backend,
}

/// How long each phase took.
#[derive(Clone, Copy, Debug, Default)]
pub struct Timings {
    /// The preprocessor (with lexing).
    pub preprocess: Duration,
    /// Parsing.
    pub parse: Duration,
    /// Name resolution, type checking, lowering and stage checks.
    pub check: Duration,
    /// Cranelift code generation and finalization.
    pub jit: Duration,
}

/// A compiled shader library.
pub struct Library {
    /// Entry points and bindings, with native function pointers.
    pub reflection: Reflection,
    /// The IR that was compiled.
    pub module: ir::Module,
    /// Warnings.
    pub warnings: Vec<Diagnostic>,
    /// Printed Cranelift IR per function, when requested.
    pub clif: Vec<(String, String)>,
    /// Disassembled machine code per function, when requested (native backend only).
    pub asm: Vec<(String, String)>,
    /// Phase timings.
    pub timings: Timings,
    code: Arc<dxr_jit::CompiledLibrary>,
}

impl Library {
    /// A handle that keeps the native code alive; the runtime holds it while it may call entries.
    pub fn code(&self) -> Arc<dyn std::any::Any + Send + Sync> {
        self.code.clone()
    }
}

impl std::fmt::Debug for Library {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Library")
            .field("reflection", &self.reflection)
            .finish_non_exhaustive()
    }
}

/// The result of checking without code generation.
pub struct Checked {
    /// The IR (meaningful only without errors).
    pub module: ir::Module,
    /// Every diagnostic, errors and warnings, in source order.
    pub diagnostics: Vec<Diagnostic>,
    /// Phase timings (no JIT).
    pub timings: Timings,
}

impl Checked {
    /// Whether any diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(|d| d.is_error())
    }
}

/// Preprocesses, parses and checks one file without includes: every diagnostic, no code.
pub fn check(sources: &mut SourceMap, file: FileId) -> Checked {
    check_with(sources, file, &Options::default(), &mut NoIncludes)
}

/// Preprocesses (with `includes` for `#include`), parses and checks one file.
pub fn check_with(
    sources: &mut SourceMap,
    file: FileId,
    opts: &Options,
    includes: &mut dyn IncludeHandler,
) -> Checked {
    check_files_with(sources, &[file], opts, includes)
}

/// Checks several files as one library, like the DXIL libraries of one state object: each file
/// is preprocessed on its own (its own macros), then their declarations form one module in the
/// order given, so entry points of one file may use types and resources of an earlier one.
pub fn check_files_with(
    sources: &mut SourceMap,
    files: &[FileId],
    opts: &Options,
    includes: &mut dyn IncludeHandler,
) -> Checked {
    let t0 = Instant::now();
    let mut diags = Vec::new();
    let mut tokens = Vec::new();
    let mut expansions = Vec::new();
    for &file in files {
        let pp = dxr_syntax::preprocess(
            sources,
            file,
            &dxr_syntax::PreprocessOptions {
                defines: opts.defines.clone(),
            },
            includes,
        );
        diags.extend(pp.diagnostics);
        // Token positions carry their file, so the streams can simply follow each other.
        tokens.extend(pp.tokens);
        expansions.extend(pp.expansions);
    }
    let t_pp = Instant::now();
    let order = TranslationOrder::new(&tokens);
    // Slang or SPIR-V-only HLSL: say so once instead of a cascade of syntax errors.
    if let Some((lo, hi, what, dialect)) = dxr_syntax::foreign_dialect(&tokens) {
        diags.push(
            Diagnostic::error(
                "E0003",
                dxr_syntax::span(lo, hi),
                format!("{what} is not HLSL that DXC compiles to DXIL"),
            )
            .with_label("another dialect")
            .with_note(dialect),
        );
        tokens.clear();
    }
    let first = files.first().copied().unwrap_or(FileId(0));
    let (ast, parse_diags) = dxr_syntax::parse_tokens(first, tokens);
    diags.extend(parse_diags);
    let t1 = Instant::now();
    let lowered = dxr_sema::lower_with(
        &ast,
        &dxr_sema::LowerOptions {
            array_sizes: opts.array_sizes.iter().cloned().collect(),
            library: opts.library,
            sixteen_bit_types: opts.sixteen_bit_types,
            shader_model: opts.shader_model,
        },
    );
    diags.extend(lowered.diagnostics);
    // Debug builds (every test) check what sema promises code generation; a violation is a
    // compiler bug, reported rather than left to crash or miscompile.
    if cfg!(debug_assertions) && !diags.iter().any(|d| d.severity == Severity::Error) {
        for e in dxr_ir::verify(&lowered.module) {
            let span = e.span.unwrap_or(Span::new(first, 0, 0));
            diags.push(
                Diagnostic::error(
                    "E9001",
                    span,
                    format!("internal error: the IR breaks an invariant: {e}"),
                )
                .with_note("this is a compiler bug: please report it with the shader"),
            );
        }
    }
    for d in &mut diags {
        add_expansion_notes(d, &expansions);
    }
    // Translation order (where the preprocessed stream reaches each place: a failed include
    // comes before the errors it causes), errors before warnings at the same place: stable
    // output for tests and CI.
    diags.sort_by_key(|d| {
        (
            order.key(d.span),
            d.span.file,
            d.span.start,
            std::cmp::Reverse(d.severity),
        )
    });
    // One report per finding: lowering can meet the same conversion twice (an operand and its
    // assignment), and DXC says it once.
    diags.dedup_by(|a, b| a.code == b.code && a.span == b.span && a.message == b.message);
    Checked {
        module: lowered.module,
        diagnostics: diags,
        timings: Timings {
            preprocess: t_pp - t0,
            parse: t1 - t_pp,
            check: t1.elapsed(),
            jit: Duration::ZERO,
        },
    }
}

/// Where the preprocessed token stream reaches each place of each file, for sorting
/// diagnostics in translation order.
struct TranslationOrder {
    /// By file: (offset, stream index) sorted by offset, with the stream index replaced by the
    /// smallest one at that offset or later (macro bodies appear where they are used).
    files: std::collections::HashMap<u32, Vec<(u32, usize)>>,
}

impl TranslationOrder {
    fn new(tokens: &[(usize, dxr_syntax::Tok, usize)]) -> TranslationOrder {
        let mut files: std::collections::HashMap<u32, Vec<(u32, usize)>> = Default::default();
        for (i, (lo, _, _)) in tokens.iter().enumerate() {
            let s = dxr_syntax::span(*lo, *lo);
            files.entry(s.file.0).or_default().push((s.start, i));
        }
        for v in files.values_mut() {
            v.sort();
            let mut min = usize::MAX;
            for e in v.iter_mut().rev() {
                min = min.min(e.1);
                e.1 = min;
            }
        }
        TranslationOrder { files }
    }

    /// The stream index of the first token at or after the span's start in its file (just
    /// after the file's last token past its end); a file without tokens sorts after the
    /// whole stream.
    fn key(&self, span: Span) -> usize {
        let Some(v) = self.files.get(&span.file.0) else {
            return usize::MAX;
        };
        let i = v.partition_point(|(o, _)| *o < span.start);
        match v.get(i) {
            Some((_, idx)) => *idx,
            None => v.last().map_or(usize::MAX, |(_, idx)| idx + 1),
        }
    }
}

/// Says "in expansion of macro X" on diagnostics that point into a macro use.
fn add_expansion_notes(d: &mut Diagnostic, expansions: &[dxr_syntax::Expansion]) {
    let inside = |s: &Span| s.file == d.span.file && s.start <= d.span.start && d.span.end <= s.end;
    // The outermost expansion covers the others; name it once.
    if let Some(e) = expansions.iter().find(|e| inside(&e.site)) {
        d.notes.push(format!("in expansion of macro `{}`", e.name));
        if let Some(def) = e.definition {
            d.secondary
                .push((def, format!("`{}` defined here", e.name)));
        }
    }
}

fn elem(ty: &ir::Type) -> Option<ElemType> {
    let scalar = elem_scalar(ty.scalar_kind()?);
    Some(ElemType {
        scalar,
        components: ty.components()?,
    })
}

fn trace_payload_types(m: &ir::Module, b: &ir::Block, out: &mut Vec<StructLayoutInfo>) {
    let add = |out: &mut Vec<StructLayoutInfo>, s: ir::StructId| {
        if let Some(i) = struct_info(m, &ir::Type::Struct(s)) {
            if !out.iter().any(|o| o.type_id == i.type_id) {
                out.push(i);
            }
        }
    };
    for (st, _) in b {
        match st {
            ir::Stmt::TraceRay(t) => add(out, t.payload_type),
            // A hit object's TraceRay passes its payload to any-hit shaders, Invoke to
            // closest-hit and miss shaders.
            ir::Stmt::HitObject(h)
                if matches!(
                    h.op,
                    dxr_abi::HitObjectOp::TraceRay | dxr_abi::HitObjectOp::Invoke
                ) =>
            {
                if let Some((_, s)) = h.data {
                    add(out, s);
                }
            }
            ir::Stmt::If(_, a, b) | ir::Stmt::Loop(a, b) => {
                trace_payload_types(m, a, out);
                trace_payload_types(m, b, out);
            }
            _ => {}
        }
    }
}

fn struct_info(m: &ir::Module, ty: &ir::Type) -> Option<StructLayoutInfo> {
    let ir::Type::Struct(s) = ty else {
        return None;
    };
    Some(StructLayoutInfo {
        name: m.struct_def(*s).name.clone(),
        size: m.size_of(ty),
        type_id: m.layout_id(*s),
    })
}

const FLOAT4: ElemType = ElemType {
    scalar: ElemScalar::Float,
    components: 4,
};

fn elem_scalar(s: ir::ScalarKind) -> ElemScalar {
    s.elem()
}

/// The structure of a buffer element type; its matrices are stored column by column unless
/// their field is `row_major` (`row_major` says whether the enclosing field is).
fn shape(m: &ir::Module, t: &ir::Type, row_major: bool) -> ElemShape {
    match t {
        ir::Type::Scalar(s) => ElemShape::Scalar(elem_scalar(*s)),
        ir::Type::Vector(s, n) => ElemShape::Vector(elem_scalar(*s), *n as u32),
        ir::Type::Matrix(s, r, c) if row_major => {
            ElemShape::Matrix(elem_scalar(*s), *r as u32, *c as u32)
        }
        ir::Type::Matrix(s, r, c) => {
            ElemShape::MatrixColumns(elem_scalar(*s), *r as u32, *c as u32)
        }
        ir::Type::Array(e, n) => ElemShape::Array(Box::new(shape(m, e, row_major)), *n),
        ir::Type::Struct(s) => {
            // Fields at their offsets, with the padding between them (and at the end) that
            // 64-bit members need.
            let mut out = Vec::new();
            let mut at = 0;
            let pad = |out: &mut Vec<(String, ElemShape)>, bytes: u32| {
                if bytes > 0 {
                    out.push((String::new(), ElemShape::Pad(bytes / 4)));
                }
            };
            for (i, (n, f)) in m.struct_def(*s).fields.iter().enumerate() {
                let o = m.field_offset(*s, i as u32);
                pad(&mut out, o - at);
                let rm = m.row_major_fields.contains(&(s.0, i as u32));
                out.push((n.clone(), shape(m, f, rm)));
                at = o + m.size_of(f);
            }
            pad(&mut out, m.size_of(t) - at);
            ElemShape::Struct(out)
        }
        _ => ElemShape::Struct(Vec::new()),
    }
}

/// A constant-buffer member as reflected fields: scalars, vectors and matrices as they are,
/// arrays and structs as one field per element and member (`a[1]`, `s.x`).
fn cbuffer_leaves(
    m: &ir::Module,
    name: &str,
    ty: &ir::Type,
    offset: u32,
    row_major: bool,
    out: &mut Vec<CBufferField>,
) {
    match ty {
        ir::Type::Matrix(k, r, c) => out.push(CBufferField {
            name: name.to_string(),
            offset,
            ty: ElemType {
                scalar: elem_scalar(*k),
                components: *c,
            },
            rows: *r as u32,
            row_major,
        }),
        ir::Type::Array(e, n) => {
            let stride = m
                .cbuffer_size(e, row_major)
                .map_or(16, |(s, _)| s.div_ceil(16) * 16);
            for i in 0..*n {
                cbuffer_leaves(
                    m,
                    &format!("{name}[{i}]"),
                    e,
                    offset + i * stride,
                    row_major,
                    out,
                );
            }
        }
        ir::Type::Struct(s) => {
            let offsets = m.cbuffer_field_offsets(*s, row_major).unwrap_or_default();
            for ((f, ft), o) in m.struct_def(*s).fields.iter().zip(offsets) {
                cbuffer_leaves(m, &format!("{name}.{f}"), ft, offset + o, row_major, out);
            }
        }
        t => {
            if let Some(ty) = elem(t) {
                out.push(CBufferField {
                    name: name.to_string(),
                    offset,
                    ty,
                    rows: 1,
                    row_major,
                });
            }
        }
    }
}

fn register(m: &ir::Module, slot: u32) -> Option<dxr_abi::Register> {
    m.registers
        .iter()
        .find(|(s, _)| *s == slot)
        .map(|(_, r)| *r)
}

/// The bindings a module declares, by slot.
fn bindings(m: &ir::Module) -> Vec<Binding> {
    let mut out = Vec::new();
    for g in &m.globals {
        if let ir::GlobalKind::Resource { slot, ty } = &g.kind {
            if slot & dxr_abi::RESOURCE_ALIAS_BIT != 0 {
                // An element chosen at run time, not a binding.
                continue;
            }
            let kind = match ty {
                ir::ResourceType::AccelerationStructure => BindingKind::AccelerationStructure,
                ir::ResourceType::RwTexture2D(k, n) => BindingKind::RwTexture2D {
                    texel: elem(&ir::Type::vec(*k, *n)).unwrap_or(FLOAT4),
                },
                ir::ResourceType::Texture(shape, k, n, rw) => BindingKind::Texture {
                    shape: *shape,
                    texel: elem(&ir::Type::vec(*k, *n)).unwrap_or(FLOAT4),
                    writable: *rw,
                },
                ir::ResourceType::Texture2D(k, n) => BindingKind::Texture2D {
                    texel: elem(&ir::Type::vec(*k, *n)).unwrap_or(FLOAT4),
                },
                ir::ResourceType::Sampler => BindingKind::Sampler,
                ir::ResourceType::ByteAddress { writable } => BindingKind::ByteAddressBuffer {
                    writable: *writable,
                },
                ir::ResourceType::Buffer { elem, writable, .. } => {
                    let shape = shape(m, elem, false);
                    BindingKind::Buffer {
                        stride: m.size_of(elem),
                        words: shape.word_kinds(),
                        writable: *writable,
                        hlsl: m.type_name(&ir::Type::Resource(ty.clone())),
                        shape,
                    }
                }
            };
            out.push(Binding {
                slot: *slot,
                name: g.name.clone(),
                kind,
                register: register(m, *slot),
            });
        }
    }
    for c in &m.cbuffers {
        let mut fields = Vec::new();
        for g in &c.fields {
            let gl = m.global(*g);
            if let ir::GlobalKind::CBufferField {
                offset,
                ty,
                row_major,
                ..
            } = &gl.kind
            {
                cbuffer_leaves(m, &gl.name, ty, *offset, *row_major, &mut fields);
            }
        }
        out.push(Binding {
            slot: c.slot,
            name: c.name.clone(),
            kind: BindingKind::ConstantBuffer {
                size: c.size,
                fields,
            },
            register: register(m, c.slot),
        });
    }
    out.sort_by_key(|b| b.slot);
    out
}

/// Compiles one file to native code. On failure, returns every diagnostic (errors and warnings).
pub fn compile(
    sources: &mut SourceMap,
    file: FileId,
    opts: &Options,
) -> Result<Library, Vec<Diagnostic>> {
    compile_with(sources, file, opts, &mut NoIncludes)
}

/// [`compile`] with an include handler.
pub fn compile_with(
    sources: &mut SourceMap,
    file: FileId,
    opts: &Options,
    includes: &mut dyn IncludeHandler,
) -> Result<Library, Vec<Diagnostic>> {
    compile_files_with(sources, &[file], opts, includes)
}

/// Compiles several files into one library ([`check_files_with`] says how they combine).
pub fn compile_files_with(
    sources: &mut SourceMap,
    files: &[FileId],
    opts: &Options,
    includes: &mut dyn IncludeHandler,
) -> Result<Library, Vec<Diagnostic>> {
    let file = files.first().copied().unwrap_or(FileId(0));
    let checked = check_files_with(sources, files, opts, includes);
    if checked.has_errors() {
        return Err(checked.diagnostics);
    }
    let m = checked.module;
    let jit = dxr_jit::compile(
        &m,
        &dxr_jit::Options {
            opt_level: opts.opt_level,
            keep_clif: opts.keep_clif,
            keep_asm: opts.keep_asm,
            math: opts.math,
            backend: opts.backend,
        },
    )
    .map_err(|e| {
        vec![
            Diagnostic::error("E9000", Span::new(file, 0, 0), e.to_string())
                .with_note("this is a compiler bug: please report it with the shader"),
        ]
    })?;
    let syncs = m.functions_reaching(|s| matches!(s, ir::Stmt::Barrier { sync: true, .. }));
    let waves = m.functions_reaching(|s| match s {
        ir::Stmt::Wave { op, .. } => op.needs_lanes(),
        _ => false,
    });
    // SM 6.9: hit objects, and RayQuery types with RAYQUERY_FLAGs (above bit 16).
    let hit_objects = m.functions_reaching_in(|f, s| match s {
        ir::Stmt::HitObject(_) => true,
        ir::Stmt::RayQuery {
            op: None,
            result: Some(l),
            ..
        } => matches!(f.locals[l.0 as usize].ty, ir::Type::RayQuery(q) if q >> 16 != 0),
        _ => false,
    });
    let queries = m.functions_reaching(|s| matches!(s, ir::Stmt::RayQuery { .. }));
    let reorders = m.functions_reaching(
        |s| matches!(s, ir::Stmt::HitObject(h) if h.op == dxr_abi::HitObjectOp::Reorder),
    );
    let traces = m.functions_reaching(|s| matches!(s, ir::Stmt::TraceRay(_)));
    let entries = m
        .entries
        .iter()
        .zip(&jit.entries)
        .map(|(e, c)| {
            let f = m.function(e.func);
            let rt = e.stage != dxr_abi::Stage::Compute;
            EntryPoint {
                name: e.name.clone(),
                stage: e.stage,
                payload: f
                    .params
                    .first()
                    .filter(|_| rt)
                    .and_then(|p| struct_info(&m, &p.ty)),
                attributes: f
                    .params
                    .get(1)
                    .filter(|_| rt)
                    .and_then(|p| struct_info(&m, &p.ty)),
                numthreads: e.numthreads,
                // The block is module-wide: an entry that never touches it still gets it
                // zeroed when another entry of the library declares groupshared memory.
                groupshared_size: if rt { 0 } else { m.groupshared_size },
                group_sync: !rt && syncs[e.func.0 as usize],
                // Outside the launch stages each invocation is a wave of its own.
                waves: matches!(
                    e.stage,
                    dxr_abi::Stage::Compute | dxr_abi::Stage::RayGeneration
                ) && waves[e.func.0 as usize],
                reorders: e.stage == dxr_abi::Stage::RayGeneration && reorders[e.func.0 as usize],
                traces: e.stage == dxr_abi::Stage::RayGeneration && traces[e.func.0 as usize],
                shader_model: if hit_objects[e.func.0 as usize] {
                    (6, 9)
                } else if queries[e.func.0 as usize] {
                    (6, 5)
                } else if rt {
                    (6, 3)
                } else {
                    (6, 0)
                },
                wave_size: e.wave_size,
                func: c.func,
            }
        })
        .collect();
    let mut trace_payloads: Vec<StructLayoutInfo> = Vec::new();
    for f in &m.functions {
        trace_payload_types(&m, &f.body, &mut trace_payloads);
    }
    let reflection = Reflection {
        entries,
        bindings: bindings(&m),
        trace_payloads,
        subobjects: m.subobjects.clone(),
    };
    let timings = Timings {
        jit: jit.compile_time,
        ..checked.timings
    };
    Ok(Library {
        reflection,
        warnings: checked.diagnostics,
        clif: jit.clif.clone(),
        asm: jit.asm.clone(),
        timings,
        module: m,
        code: Arc::new(jit),
    })
}

/// The IR text of a file that checks cleanly, or its diagnostics.
pub fn ir_text(sources: &mut SourceMap, file: FileId) -> Result<String, Vec<Diagnostic>> {
    let checked = check(sources, file);
    if checked.has_errors() {
        return Err(checked.diagnostics);
    }
    Ok(ir::print_module(&checked.module))
}
