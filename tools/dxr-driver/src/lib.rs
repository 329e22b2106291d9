//! Run files, the embedded default scene, and rendering: what `dxr-run render` does, as a library
//! so that tests and benchmarks take the same path as the command line.
//!
//! All file IO of the project lives here and in `main.rs`.

mod bind;
mod fnv;
mod heatmap;
mod load;
mod obj;
mod output;
mod raytree;
mod render;
mod scene;

pub mod budget;
pub mod check;
pub mod mesh;
pub mod report;
pub mod runfile;
pub mod scene_data;
pub mod shard;

use bind::bind_resources;
use dxr_abi::BindingKind;
pub use dxr_compiler::{Backend, MathMode};
use dxr_compiler::{Library, OptLevel, Options};
use dxr_diag::{Diagnostic, SourceMap};
use dxr_runtime::{
    AccelerationStructure, Bindings, DispatchOptions, DispatchStats, HitGroupDesc, Pipeline,
    PipelineDesc, Resource, RuntimeError, Stage, Texture,
};
use dxr_scene::TriangleMesh;
pub use dxr_scene::{BuildOptions, BvhQuality, TriangleTest};
use glam::Vec3;
pub use heatmap::{Heatmap, HeatmapKind};
pub use load::{
    camera_basis, compile_run, compile_run_for, compile_run_with, count_line, default_camera,
    default_scene, embedded_run, inverse_view_projection, load, parse_define, read_source,
    render_diagnostics, run_math_mode, FsIncludes, Run,
};
pub use output::{
    compare, image_kind, srgb_encode, to_rgba8, write_buffer, write_exr, write_image, write_png,
    BufferDump, Comparison, ImageKind, Outputs,
};
pub use raytree::{draw_ray_tree, segment_colour, CameraView};
pub use render::{frame, print_lines, render, PhaseTimings, RenderOptions, Rendered};
use runfile::{CameraSpec, RunFile};
use scene::wants_scene_data;
pub use scene::{
    pipeline_desc, scene_accel, scene_accel_full, scene_accel_with, scene_build_options,
    scene_mesh, scene_mesh_full,
};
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
    /// The command line asks for something impossible (exit 2).
    Usage(String),
}

impl RunError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            RunError::Compile(_) => 1,
            RunError::Io(..) | RunError::RunFile(_) => 3,
            RunError::Runtime(_) => 4,
            RunError::Usage(_) => 2,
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
            RunError::Usage(m) => write!(f, "error: {m}"),
        }
    }
}

impl std::error::Error for RunError {}
