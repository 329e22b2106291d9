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
mod resources;

pub use dispatch::{dispatch, DispatchOptions, DispatchStats};
pub use dxr_abi::{ElemScalar, ElemType, Stage};
pub use resources::{AddressMode, Bindings, Filter, Resource, Sampler, Texture};

use dxr_abi::{EntryPoint, Reflection};
use dxr_scene::{TriangleBlas, TriangleMesh};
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
    /// A shader faulted. `pixel` is the dispatch index of the ray-generation thread.
    Shader {
        /// What happened.
        message: String,
        /// The DispatchRaysIndex of the failing thread.
        pixel: [u32; 3],
        /// How many threads failed in all.
        failed_threads: u64,
    },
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
            } => {
                write!(
                    f,
                    "shader fault at DispatchRaysIndex ({}, {}, {}): {message}",
                    pixel[0], pixel[1], pixel[2]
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
}

/// How shaders are arranged into a pipeline (the shader tables of `D3D12_DISPATCH_RAYS_DESC`).
#[derive(Clone, Debug)]
pub struct PipelineDesc {
    /// The ray-generation shader.
    pub raygen: String,
    /// Miss shaders by `MissShaderIndex`; `None` is a null record (no shader runs).
    pub miss: Vec<Option<String>>,
    /// Hit groups by hit-group index.
    pub hit_groups: Vec<HitGroupDesc>,
    /// `MaxTraceRecursionDepth` (0 to 31).
    pub max_recursion_depth: u32,
}

/// A compiled pipeline, ready to dispatch.
pub struct Pipeline {
    pub(crate) raygen: EntryPoint,
    pub(crate) miss: Vec<Option<EntryPoint>>,
    pub(crate) hit_groups: Vec<Option<EntryPoint>>,
    pub(crate) max_recursion_depth: u32,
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
        let raygen = find(&desc.raygen, Stage::RayGeneration)?;
        let miss = desc
            .miss
            .iter()
            .map(|m| m.as_deref().map(|n| find(n, Stage::Miss)).transpose())
            .collect::<Result<Vec<_>, _>>()?;
        let hit_groups = desc
            .hit_groups
            .iter()
            .map(|h| {
                h.closest_hit
                    .as_deref()
                    .map(|n| find(n, Stage::ClosestHit))
                    .transpose()
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Pipeline {
            raygen,
            miss,
            hit_groups,
            max_recursion_depth: desc.max_recursion_depth,
            reflection,
            _code: code,
        })
    }

    /// The library's reflection (entry points and bindings).
    pub fn reflection(&self) -> &Reflection {
        &self.reflection
    }
}

/// An acceleration structure: for now one triangle geometry with an identity instance.
#[derive(Debug)]
pub struct AccelerationStructure {
    pub(crate) blas: TriangleBlas,
}

impl AccelerationStructure {
    /// Builds the structure over a triangle mesh.
    pub fn from_mesh(mesh: &TriangleMesh) -> Result<AccelerationStructure, dxr_scene::SceneError> {
        Ok(AccelerationStructure {
            blas: TriangleBlas::build(mesh)?,
        })
    }

    /// How long the BVH build took.
    pub fn build_time(&self) -> std::time::Duration {
        self.blas.build_time
    }

    /// The triangle BVH.
    pub fn blas(&self) -> &TriangleBlas {
        &self.blas
    }
}
