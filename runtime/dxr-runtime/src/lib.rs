//! Runs a ray-tracing pipeline on the CPU: `DispatchRays` over the launch grid, `TraceRay` with
//! closest-hit and miss shaders, resources, and the stage table enforced again at run time.
//!
//! The runtime never depends on the compiler. It receives a [`dxr_abi::Reflection`] (entry points
//! with native function pointers, and the bindings they expect) plus a keep-alive handle for the
//! code, and calls entries through the [`dxr_abi::EntryFn`] ABI. Every host function catches
//! panics and turns problems into a [`RuntimeError`]: a shader can stop a dispatch, never crash
//! the process.
//!
//! ```
//! use dxr_runtime::{Texture, ElemType, ElemScalar};
//! let t = Texture::new(2, 2, ElemType { scalar: ElemScalar::Float, components: 4 });
//! assert_eq!(t.texel_f32(1, 1), vec![0.0; 4]);
//! ```

mod dispatch;
mod group;
mod hit_object;
mod host;
mod ray_query;
mod resources;
mod sampling;
mod sysval;
mod trace;
mod wave;

pub use dispatch::{
    dispatch, DispatchOptions, DispatchStats, Heat, PrintLine, PrintLog, Progress, RaySegment,
    WAVE_SIZES,
};
pub use dxr_abi::{ElemScalar, ElemType, Stage};
pub use resources::{AddressMode, Bindings, Filter, Resource, Sampler, Texture};

use dxr_abi::{EntryPoint, Reflection};
use dxr_scene::{Blas, BlasGeometry, Geometry, Instance, Tlas, TriangleBlas, TriangleMesh};
use std::any::Any;
use std::sync::Arc;

/// What went wrong while setting up or running a dispatch.
#[derive(Clone, Debug, PartialEq)]
pub enum RuntimeError {
    /// The pipeline description names an entry point the library does not export, or one of
    /// the wrong stage.
    Pipeline(String),
    /// A binding is missing or does not match the shader's declaration.
    Binding(String),
    /// A shader faulted. `pixel` is the dispatch index of the ray-generation thread (the
    /// `SV_DispatchThreadID` of a compute thread).
    Shader {
        /// What happened.
        message: String,
        /// Where in the shader source, when the runtime knows (the loop that ran out of
        /// budget); the compiler's source map turns it into a file and line.
        source: Option<SourceOffset>,
        /// The DispatchRaysIndex (or SV_DispatchThreadID) of the failing thread.
        pixel: [u32; 3],
        /// How many threads failed in all.
        failed_threads: u64,
        /// Whether the dispatch ran a compute shader.
        compute: bool,
        /// What the shaders printed before and while the dispatch failed.
        prints: PrintLog,
    },
}

/// A byte offset in one of the compiled source files, as the compiler numbered them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SourceOffset {
    /// The file's number in the compiler's source map.
    pub file: u32,
    /// The byte offset in it.
    pub offset: u32,
}

impl std::fmt::Display for RuntimeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RuntimeError::Pipeline(m) => write!(f, "pipeline error: {m}"),
            RuntimeError::Binding(m) => write!(f, "binding error: {m}"),
            RuntimeError::Shader {
                message,
                pixel,
                failed_threads,
                compute,
                ..
            } => {
                write!(
                    f,
                    "shader fault at {} ({}, {}, {}): {message}",
                    if *compute {
                        "SV_DispatchThreadID"
                    } else {
                        "DispatchRaysIndex"
                    },
                    pixel[0],
                    pixel[1],
                    pixel[2]
                )?;
                if *failed_threads > 1 {
                    write!(f, " ({} threads failed in all)", failed_threads)?;
                }
                Ok(())
            }
        }
    }
}

impl std::error::Error for RuntimeError {}

/// A hit group: the shaders that run for hits on the geometry that selects it.
#[derive(Clone, Debug, Default)]
pub struct HitGroupDesc {
    /// The closest-hit shader, if any.
    pub closest_hit: Option<String>,
    /// The any-hit shader, if any.
    pub any_hit: Option<String>,
    /// The intersection shader (procedural hit groups).
    pub intersection: Option<String>,
    /// Local root arguments of the record: constant-buffer fields by name, as 32-bit words.
    /// Every constant buffer one of them belongs to becomes local to this record: its shaders
    /// read the record's copy (zero except for the fields given) instead of the global binding.
    pub local: Vec<(String, Vec<u32>)>,
}

/// A miss or callable shader record: the shader and its local root arguments.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ShaderRecord {
    /// The entry point.
    pub shader: String,
    /// Local root arguments: constant-buffer fields by name, as 32-bit words (as for
    /// [`HitGroupDesc::local`]).
    pub local: Vec<(String, Vec<u32>)>,
}

impl From<&str> for ShaderRecord {
    fn from(shader: &str) -> ShaderRecord {
        ShaderRecord {
            shader: shader.to_string(),
            local: Vec::new(),
        }
    }
}

impl From<String> for ShaderRecord {
    fn from(shader: String) -> ShaderRecord {
        ShaderRecord {
            shader,
            local: Vec::new(),
        }
    }
}

/// A miss or callable record after resolution.
#[derive(Clone, Debug)]
pub(crate) struct Record {
    pub entry: EntryPoint,
    /// Constant buffers local to the record: binding slot and contents.
    pub local: Vec<(u32, Vec<u8>)>,
}

/// A hit group's entry points.
#[derive(Clone, Debug, Default)]
pub(crate) struct HitGroup {
    pub closest_hit: Option<EntryPoint>,
    pub any_hit: Option<EntryPoint>,
    pub intersection: Option<EntryPoint>,
    /// Constant buffers local to the record: binding slot and contents.
    pub local: Vec<(u32, Vec<u8>)>,
}

/// How shaders are arranged into a pipeline (the shader tables of `D3D12_DISPATCH_RAYS_DESC`).
#[derive(Clone, Debug)]
pub struct PipelineDesc {
    /// The ray-generation shader, or a compute shader: then [`crate::dispatch`] counts thread
    /// groups (D3D12 `Dispatch`) and the shader tables are not used.
    pub raygen: String,
    /// Miss shaders by `MissShaderIndex`; `None` is a null record (no shader runs).
    pub miss: Vec<Option<ShaderRecord>>,
    /// Hit groups by hit-group index; `None` is a null record.
    pub hit_groups: Vec<Option<HitGroupDesc>>,
    /// Callable shaders by `CallShader` index; `None` is a null record.
    pub callables: Vec<Option<ShaderRecord>>,
    /// `MaxTraceRecursionDepth` (0 to 31).
    pub max_recursion_depth: u32,
    /// `D3D12_RAYTRACING_SHADER_CONFIG`: the largest payload and attribute structs, in bytes
    /// (`None`: no limit beyond DXR's 32-byte attribute maximum).
    pub max_payload_size: Option<u32>,
    /// See `max_payload_size`.
    pub max_attribute_size: Option<u32>,
    /// `D3D12_RAYTRACING_PIPELINE_FLAGS` ([`pipeline_flags`]).
    pub flags: u32,
}

/// `D3D12_RAYTRACING_PIPELINE_FLAGS` (fact sheet §3).
pub mod pipeline_flags {
    /// `SKIP_TRIANGLES`: every TraceRay of the pipeline walks as with RAY_FLAG_SKIP_TRIANGLES
    /// (RayFlags() does not show it).
    pub const SKIP_TRIANGLES: u32 = 0x100;
    /// `SKIP_PROCEDURAL_PRIMITIVES`: as with RAY_FLAG_SKIP_PROCEDURAL_PRIMITIVES.
    pub const SKIP_PROCEDURAL_PRIMITIVES: u32 = 0x200;
    /// `ALLOW_OPACITY_MICROMAPS`: TraceRay applies opacity micromaps; a ray that meets one in a
    /// pipeline without it is an error ([policy]: DXR leaves it undefined).
    pub const ALLOW_OPACITY_MICROMAPS: u32 = 0x400;
}

/// A compiled pipeline, ready to dispatch.
pub struct Pipeline {
    pub(crate) raygen: EntryPoint,
    pub(crate) miss: Vec<Option<Record>>,
    pub(crate) hit_groups: Vec<Option<HitGroup>>,
    pub(crate) callables: Vec<Option<Record>>,
    pub(crate) max_recursion_depth: u32,
    /// [`PipelineDesc::flags`].
    pub(crate) flags: u32,
    /// Some hit group has an any-hit shader (else every triangle hit commits without one).
    pub(crate) any_hit: bool,
    pub(crate) reflection: Reflection,
    _code: Arc<dyn Any + Send + Sync>,
}

impl std::fmt::Debug for Pipeline {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Pipeline")
            .field("raygen", &self.raygen.name)
            .finish_non_exhaustive()
    }
}

/// The largest `MaxTraceRecursionDepth` DXR allows.
pub const MAX_DECLARABLE_RECURSION_DEPTH: u32 = 31;

impl Pipeline {
    /// Builds a pipeline from a library's reflection. `code` keeps the native code alive.
    pub fn new(
        reflection: Reflection,
        code: Arc<dyn Any + Send + Sync>,
        desc: &PipelineDesc,
    ) -> Result<Pipeline, RuntimeError> {
        let find = |name: &str, stage: Stage| -> Result<EntryPoint, RuntimeError> {
            let e = reflection.entry(name).ok_or_else(|| {
                let names: Vec<&str> = reflection.entries.iter().map(|e| e.name.as_str()).collect();
                RuntimeError::Pipeline(format!(
                    "no entry point `{name}` in the library (it has: {})",
                    names.join(", ")
                ))
            })?;
            if e.stage != stage {
                return Err(RuntimeError::Pipeline(format!(
                    "`{name}` is a {} shader, but it is used as {stage}",
                    e.stage
                )));
            }
            Ok(e.clone())
        };
        if desc.max_recursion_depth > MAX_DECLARABLE_RECURSION_DEPTH {
            return Err(RuntimeError::Pipeline(format!(
                "max_recursion_depth is {}, but DXR allows at most {MAX_DECLARABLE_RECURSION_DEPTH}",
                desc.max_recursion_depth
            )));
        }
        if desc.max_attribute_size.is_some_and(|n| n > 32) {
            return Err(RuntimeError::Pipeline(format!(
                "max_attribute_size is {}, but DXR allows at most 32 bytes",
                desc.max_attribute_size.unwrap_or_default()
            )));
        }
        let raygen = match reflection.entry(&desc.raygen) {
            Some(e) if e.stage == Stage::Compute => e.clone(),
            _ => find(&desc.raygen, Stage::RayGeneration)?,
        };
        let record = |r: &Option<ShaderRecord>, s: Stage| -> Result<Option<Record>, RuntimeError> {
            r.as_ref()
                .map(|r| {
                    Ok(Record {
                        entry: find(&r.shader, s)?,
                        local: local_buffers(&reflection, &r.local)?,
                    })
                })
                .transpose()
        };
        let miss = desc
            .miss
            .iter()
            .map(|m| record(m, Stage::Miss))
            .collect::<Result<Vec<_>, _>>()?;
        let opt = |n: &Option<String>, s: Stage| n.as_deref().map(|n| find(n, s)).transpose();
        let hit_groups = desc
            .hit_groups
            .iter()
            .map(|h| {
                h.as_ref()
                    .map(|h| {
                        let g = HitGroup {
                            closest_hit: opt(&h.closest_hit, Stage::ClosestHit)?,
                            any_hit: opt(&h.any_hit, Stage::AnyHit)?,
                            intersection: opt(&h.intersection, Stage::Intersection)?,
                            local: local_buffers(&reflection, &h.local)?,
                        };
                        check_attributes(&g)?;
                        Ok::<_, RuntimeError>(g)
                    })
                    .transpose()
            })
            .collect::<Result<Vec<_>, _>>()?;
        check_payloads(&reflection, &miss, &hit_groups)?;
        check_sizes(desc, &reflection, &miss, &hit_groups)?;
        let callables = desc
            .callables
            .iter()
            .map(|c| record(c, Stage::Callable))
            .collect::<Result<Vec<_>, _>>()?;
        let any_hit = hit_groups
            .iter()
            .any(|g| g.as_ref().is_some_and(|g| g.any_hit.is_some()));
        Ok(Pipeline {
            raygen,
            miss,
            hit_groups,
            callables,
            max_recursion_depth: desc.max_recursion_depth,
            flags: desc.flags,
            any_hit,
            reflection,
            _code: code,
        })
    }

    /// The library's reflection (entry points and bindings).
    pub fn reflection(&self) -> &Reflection {
        &self.reflection
    }
}

/// A top-level acceleration structure (instances of bottom-level structures).
#[derive(Debug)]
pub struct AccelerationStructure {
    pub(crate) tlas: Tlas,
    build_time: std::time::Duration,
}

impl AccelerationStructure {
    /// One identity instance (ID 0, mask 0xFF, no flags) of one triangle geometry (no flags).
    pub fn from_mesh(mesh: &TriangleMesh) -> Result<AccelerationStructure, dxr_scene::SceneError> {
        AccelerationStructure::from_mesh_with(mesh, &dxr_scene::BuildOptions::default())
    }

    /// [`AccelerationStructure::from_mesh`] with a BVH quality and a triangle test.
    pub fn from_mesh_with(
        mesh: &TriangleMesh,
        options: &dxr_scene::BuildOptions,
    ) -> Result<AccelerationStructure, dxr_scene::SceneError> {
        let start = std::time::Instant::now();
        let blas = Blas {
            geometries: vec![BlasGeometry {
                geometry: Geometry::Triangles(TriangleBlas::build_with(mesh, options)?),
                opaque: false,
                no_duplicate_anyhit: false,
                omm: None,
            }],
        };
        let mut a = AccelerationStructure::from_instances(vec![Instance {
            transform: dxr_scene::IDENTITY,
            id: 0,
            mask: 0xFF,
            contribution: 0,
            flags: 0,
            blas: Some(Arc::new(blas)),
        }]);
        a.build_time = start.elapsed();
        Ok(a)
    }

    /// A top-level structure over instances.
    pub fn from_instances(instances: Vec<Instance>) -> AccelerationStructure {
        let start = std::time::Instant::now();
        let tlas = Tlas::build(instances);
        AccelerationStructure {
            tlas,
            build_time: start.elapsed(),
        }
    }

    /// How long the BVH builds took.
    pub fn build_time(&self) -> std::time::Duration {
        self.build_time
    }

    /// The top-level structure.
    pub fn tlas(&self) -> &Tlas {
        &self.tlas
    }

    /// The closest triangle hit along a world-space ray, ignoring shaders and flags (for tools
    /// and reference renderers).
    pub fn closest_hit(&self, ray: &dxr_scene::RayInput) -> Option<dxr_scene::TriangleHit> {
        self.tlas.nearest_triangle(ray, 0xFF, false).map(|h| h.hit)
    }

    /// Whether any triangle lies along a world-space ray (the first one found ends the walk),
    /// ignoring shaders and flags: the occlusion query of a shadow ray.
    pub fn occluded(&self, ray: &dxr_scene::RayInput) -> bool {
        self.tlas.nearest_triangle(ray, 0xFF, true).is_some()
    }
}

/// Resolves a record's local root arguments to whole constant buffers.
fn local_buffers(
    reflection: &Reflection,
    fields: &[(String, Vec<u32>)],
) -> Result<Vec<(u32, Vec<u8>)>, RuntimeError> {
    let mut out: Vec<(u32, Vec<u8>)> = Vec::new();
    for (name, words) in fields {
        let found = reflection.bindings.iter().find_map(|b| match &b.kind {
            dxr_abi::BindingKind::ConstantBuffer { size, fields } => fields
                .iter()
                .find(|f| &f.name == name)
                .map(|f| (b.slot, *size, f.clone())),
            _ => None,
        });
        let Some((slot, size, f)) = found else {
            return Err(RuntimeError::Pipeline(format!(
                "local root argument `{name}` is not a field of any constant buffer the shaders declare"
            )));
        };
        if words.len() != f.words() {
            return Err(RuntimeError::Pipeline(format!(
                "local root argument `{name}` is {}, which needs {} values, got {}",
                f.hlsl(),
                f.words(),
                words.len()
            )));
        }
        let i = match out.iter().position(|(s, _)| *s == slot) {
            Some(i) => i,
            None => {
                out.push((slot, vec![0; size as usize]));
                out.len() - 1
            }
        };
        for (w, o) in words.iter().zip(f.word_offsets()) {
            let o = o as usize;
            out[i].1[o..o + 4].copy_from_slice(&w.to_le_bytes());
        }
    }
    Ok(out)
}

/// A hit group's shaders agree on one attribute struct, and a triangle hit group's is
/// `BuiltInTriangleIntersectionAttributes` (8 bytes); DXR rejects such a state object.
fn check_attributes(g: &HitGroup) -> Result<(), RuntimeError> {
    let with = |e: &Option<EntryPoint>| {
        e.as_ref()
            .and_then(|e| e.attributes.as_ref().map(|a| (e.name.clone(), a.clone())))
    };
    let ch = with(&g.closest_hit);
    let ah = with(&g.any_hit);
    if let (Some((cn, ca)), Some((an, aa))) = (&ch, &ah) {
        if ca.type_id != aa.type_id || ca.size != aa.size {
            return Err(RuntimeError::Pipeline(format!(
                "hit group shaders disagree on the attributes: closest-hit `{cn}` takes `{}`, any-hit `{an}` takes `{}`",
                ca.name, aa.name
            )));
        }
    }
    if g.intersection.is_none() {
        if let Some((n, a)) = ch.or(ah) {
            if a.size != 8 {
                return Err(RuntimeError::Pipeline(format!(
                    "`{n}` takes `{}` ({} bytes), but a triangle hit group (no intersection shader) passes BuiltInTriangleIntersectionAttributes (8 bytes)",
                    a.name, a.size
                )));
            }
        }
    }
    Ok(())
}

/// Every shader a TraceRay can reach: the miss table and each hit group's shaders.
fn table_shaders<'a>(
    miss: &'a [Option<Record>],
    hit_groups: &'a [Option<HitGroup>],
) -> impl Iterator<Item = &'a EntryPoint> {
    miss.iter()
        .flatten()
        .map(|r| &r.entry)
        .chain(hit_groups.iter().flatten().flat_map(|g| {
            [&g.closest_hit, &g.any_hit, &g.intersection]
                .into_iter()
                .flatten()
        }))
}

/// When every TraceRay of the library passes one payload type, each miss, closest-hit and any-hit
/// shader in the tables must take it (with several types, the match is checked per ray).
fn check_payloads(
    reflection: &Reflection,
    miss: &[Option<Record>],
    hit_groups: &[Option<HitGroup>],
) -> Result<(), RuntimeError> {
    let [only] = reflection.trace_payloads.as_slice() else {
        return Ok(());
    };
    for e in table_shaders(miss, hit_groups) {
        if let Some(p) = &e.payload {
            if p.type_id != only.type_id || p.size != only.size {
                return Err(RuntimeError::Pipeline(format!(
                    "{} shader `{}` takes payload `{}` ({} bytes), but every TraceRay in the library passes `{}` ({} bytes)",
                    e.stage, e.name, p.name, p.size, only.name, only.size
                )));
            }
        }
    }
    Ok(())
}

/// The shader config's size limits against every payload and attribute struct in the pipeline.
fn check_sizes(
    desc: &PipelineDesc,
    reflection: &Reflection,
    miss: &[Option<Record>],
    hit_groups: &[Option<HitGroup>],
) -> Result<(), RuntimeError> {
    let shaders: Vec<&EntryPoint> = table_shaders(miss, hit_groups).collect();
    if let Some(max) = desc.max_payload_size {
        let payloads = shaders
            .iter()
            .filter_map(|e| {
                e.payload
                    .as_ref()
                    .map(|p| (format!("{} shader `{}`", e.stage, e.name), p))
            })
            .chain(
                reflection
                    .trace_payloads
                    .iter()
                    .map(|p| ("a TraceRay".to_string(), p)),
            );
        for (who, p) in payloads {
            if p.size > max {
                return Err(RuntimeError::Pipeline(format!(
                    "{who} uses payload `{}` of {} bytes, above max_payload_size {max}",
                    p.name, p.size
                )));
            }
        }
    }
    if let Some(max) = desc.max_attribute_size {
        for e in &shaders {
            if let Some(a) = e.attributes.as_ref().filter(|a| a.size > max) {
                return Err(RuntimeError::Pipeline(format!(
                    "{} shader `{}` takes attributes `{}` of {} bytes, above max_attribute_size {max}",
                    e.stage, e.name, a.name, a.size
                )));
            }
        }
    }
    Ok(())
}
