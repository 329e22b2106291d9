//! The TOML run file (`spec/run-files.md`). Unknown keys are errors, so a typo never goes
//! unnoticed.

use serde::Deserialize;
use std::collections::BTreeMap;

/// A whole run file.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunFile {
    /// The shader file, relative to the run file; or several, compiled into one library.
    pub shader: ShaderFiles,
    /// Preprocessor definitions.
    #[serde(default)]
    pub defines: BTreeMap<String, String>,
    /// `#include` search directories, relative to the run file.
    #[serde(default)]
    pub include_dirs: Vec<String>,
    /// How transcendentals are computed: `"dxc"` (default), `"precise"` or `"fast"`
    /// (spec/precision.md).
    pub math: Option<String>,
    /// Shader tables and limits.
    pub pipeline: Option<PipelineSpec>,
    /// The DispatchRays grid.
    pub dispatch: Option<DispatchSpec>,
    /// Geometry.
    pub scene: Option<SceneSpec>,
    /// A camera written into named cbuffer fields.
    pub camera: Option<CameraSpec>,
    /// What to write.
    pub output: Option<OutputSpec>,
    /// Constant-buffer field values by name: numbers or arrays of numbers.
    #[serde(default)]
    pub cbuffer: BTreeMap<String, toml::Value>,
    /// Buffer contents by binding name.
    #[serde(default)]
    pub buffers: BTreeMap<String, BufferSpec>,
    /// Textures by binding name.
    #[serde(default)]
    pub textures: BTreeMap<String, TextureSpec>,
    /// Samplers by binding name.
    #[serde(default)]
    pub samplers: BTreeMap<String, SamplerSpec>,
    /// Descriptor counts of unbounded resource arrays (`Texture2D t[]`) by name. An array not
    /// named here gets one more than the highest element index the bindings above use.
    #[serde(default)]
    pub resource_arrays: BTreeMap<String, u32>,
}

impl RunFile {
    /// The descriptor count of each unbounded array the run can mean: the explicit ones, and for
    /// every other `name[i]` binding key, the highest `i` + 1.
    pub fn array_sizes(&self) -> Vec<(String, u32)> {
        let mut sizes = self.resource_arrays.clone();
        let keys = self
            .buffers
            .keys()
            .chain(self.textures.keys())
            .chain(self.samplers.keys());
        for k in keys {
            let Some((name, rest)) = k.split_once('[') else {
                continue;
            };
            let Some(Ok(i)) = rest.strip_suffix(']').map(str::parse::<u32>) else {
                continue;
            };
            if !self.resource_arrays.contains_key(name) {
                let e = sizes.entry(name.to_string()).or_insert(0);
                *e = (*e).max(i.saturating_add(1));
            }
        }
        sizes.into_iter().collect()
    }
}

/// `shader = "a.hlsl"` or `shader = ["raygen.hlsl", "hits.hlsl"]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum ShaderFiles {
    /// One file.
    One(String),
    /// Several files, one library.
    Many(Vec<String>),
}

impl Default for ShaderFiles {
    fn default() -> ShaderFiles {
        ShaderFiles::One(String::new())
    }
}

impl ShaderFiles {
    /// The files in order.
    pub fn files(&self) -> Vec<&str> {
        match self {
            ShaderFiles::One(f) => vec![f.as_str()],
            ShaderFiles::Many(v) => v.iter().map(String::as_str).collect(),
        }
    }
}

/// `[buffers.NAME]`
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BufferSpec {
    /// Values, converted word by word to the element's scalar kinds.
    pub data: Option<Vec<toml::Value>>,
    /// Or: this many zero-filled elements.
    pub count: Option<u32>,
    /// Or: scene data (`spec/run-files.md`, "Scene buffers").
    pub scene: Option<String>,
    /// Or: a file, relative to the run file: `.json` (an array of numbers or of arrays of
    /// numbers, converted to the element's scalar kinds), anything else raw little-endian words.
    pub file: Option<String>,
    /// The hidden counter's initial value (structured buffers: `IncrementCounter`, `Append`,
    /// `Consume`; a ConsumeStructuredBuffer's count of elements to consume).
    pub counter: Option<u32>,
}

/// `[textures.NAME]`
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TextureSpec {
    /// An image file (PNG), sRGB-decoded to linear values.
    pub file: Option<String>,
    /// Or inline: width in texels.
    pub width: Option<u32>,
    /// Inline height.
    pub height: Option<u32>,
    /// Inline texel values, row by row (and layer by layer).
    pub data: Option<Vec<f32>>,
    /// Inline: layers (array slices, 3D slices, 6 cube faces +X −X +Y −Y +Z −Z; default 1).
    pub layers: Option<u32>,
    /// Or: one image file per layer, in order.
    pub files: Option<Vec<String>>,
}

/// `[samplers.NAME]`
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SamplerSpec {
    /// `"point"` or `"linear"` (default).
    pub filter: Option<String>,
    /// `"wrap"` (default), `"clamp"`, `"mirror"` or `"border"` for both axes.
    pub address: Option<String>,
    /// Address mode for u.
    pub address_u: Option<String>,
    /// Address mode for v.
    pub address_v: Option<String>,
    /// A `SamplerComparisonState`'s function: `"less"`, `"less_equal"`, `"greater"`,
    /// `"greater_equal"`, `"equal"`, `"not_equal"`, `"never"` or `"always"`.
    pub comparison: Option<String>,
}

/// `[pipeline]`
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PipelineSpec {
    /// The ray-generation entry.
    pub raygen: Option<String>,
    /// Miss records by MissShaderIndex: entry names, or `{ shader, local }` tables.
    pub miss: Option<Vec<RecordSpec>>,
    /// Hit groups by index.
    pub hit_groups: Option<Vec<HitGroupSpec>>,
    /// MaxTraceRecursionDepth (default 1).
    pub max_recursion_depth: Option<u32>,
    /// D3D12_RAYTRACING_SHADER_CONFIG::MaxPayloadSizeInBytes.
    pub max_payload_size: Option<u32>,
    /// D3D12_RAYTRACING_SHADER_CONFIG::MaxAttributeSizeInBytes (at most 32).
    pub max_attribute_size: Option<u32>,
    /// Callable records by CallShader index: entry names, or `{ shader, local }` tables.
    pub callables: Option<Vec<RecordSpec>>,
    /// `D3D12_RAYTRACING_PIPELINE_FLAGS`: "allow_opacity_micromaps".
    pub flags: Option<Vec<String>>,
}

/// A miss or callable record: an entry name, or the entry with local root arguments.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum RecordSpec {
    /// `"Miss"`
    Name(String),
    /// `{ shader = "Miss", local = { tint = [1.0, 0.0, 0.0] } }`
    Record(RecordTable),
}

/// `{ shader = "…", local = { … } }`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordTable {
    /// The entry point.
    pub shader: String,
    /// Local root arguments: constant-buffer fields by name.
    pub local: Option<toml::Table>,
}

/// One hit group.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HitGroupSpec {
    /// The closest-hit entry.
    pub closest_hit: Option<String>,
    /// The any-hit entry.
    pub any_hit: Option<String>,
    /// The intersection entry (procedural geometry).
    pub intersection: Option<String>,
    /// Local root arguments: constant-buffer fields by name (`{ tint = [1.0, 0.0, 0.0] }`).
    pub local: Option<toml::Table>,
}

/// `[dispatch]`
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DispatchSpec {
    /// Width (default 512).
    pub width: Option<u32>,
    /// Height (default 512).
    pub height: Option<u32>,
    /// Depth (default 1).
    pub depth: Option<u32>,
}

/// `[scene]`
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    /// The acceleration-structure binding that receives the scene (default: the first one).
    pub accel: Option<String>,
    /// `"default"`: the embedded scene.
    pub geometry: Option<String>,
    /// A mesh file (.obj, .ply, optionally .gz), relative to the run file.
    pub file: Option<String>,
    /// Inline vertex positions.
    pub positions: Option<Vec<[f32; 3]>>,
    /// Inline triangles.
    pub indices: Option<Vec<[u32; 3]>>,
    /// Bottom-level structures.
    #[serde(default)]
    pub blas: Vec<BlasSpec>,
    /// Instances; when present they make up the scene.
    #[serde(default)]
    pub instance: Vec<InstanceSpec>,
    /// BVH build quality: `"fast"`, `"medium"` (default) or `"high"` (spec/precision.md).
    pub bvh: Option<String>,
    /// Ray/triangle test: `"watertight"` (default), `"fast"` or `"reference"`.
    pub intersection: Option<String>,
}

/// `[[scene.blas]]`
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlasSpec {
    /// The name instances refer to.
    pub name: String,
    /// Geometries in order (their index is GeometryIndex()).
    #[serde(default)]
    pub geometry: Vec<GeometrySpec>,
}

/// `[[scene.blas.geometry]]`
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometrySpec {
    /// Triangle vertex positions.
    pub positions: Option<Vec<[f32; 3]>>,
    /// Triangles.
    pub indices: Option<Vec<[u32; 3]>>,
    /// Procedural boxes: min x, y, z, max x, y, z.
    pub aabbs: Option<Vec<[f32; 6]>>,
    /// A mesh file (.obj, .ply, optionally .gz).
    pub file: Option<String>,
    /// The embedded default mesh.
    #[serde(default)]
    pub default: bool,
    /// `D3D12_RAYTRACING_GEOMETRY_FLAG_OPAQUE`
    #[serde(default)]
    pub opaque: bool,
    /// `D3D12_RAYTRACING_GEOMETRY_FLAG_NO_DUPLICATE_ANYHIT_INVOCATION`
    #[serde(default)]
    pub no_duplicate_anyhit: bool,
    /// An opacity micromap array linked to the triangles (DXR 1.2).
    pub omm: Option<OmmSpec>,
}

/// `omm = { maps = [...], indices = [...], base = 0 }` of a triangle geometry.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OmmSpec {
    /// The micromap array.
    pub maps: Vec<OmmMapSpec>,
    /// Per triangle: a map of `maps` (plus `base`), or -1 fully transparent, -2 fully opaque,
    /// -3 fully unknown-transparent, -4 fully unknown-opaque; without it, triangle i takes map
    /// `base + i`.
    pub indices: Option<Vec<i32>>,
    /// `OpacityMicromapBaseLocation`.
    #[serde(default)]
    pub base: u32,
}

/// One micromap: `{ format = 4, level = 1, states = [0, 2, 1, 3] }`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OmmMapSpec {
    /// 2 or 4 states.
    pub format: u32,
    /// Subdivision level, 0 to 12: 4^level micro-triangles.
    pub level: u32,
    /// One state per micro-triangle in curve order: 0 transparent, 1 opaque, 2
    /// unknown-transparent, 3 unknown-opaque.
    pub states: Vec<u8>,
}

/// `[[scene.instance]]`
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InstanceSpec {
    /// The bottom-level structure (none: an inactive instance).
    pub blas: Option<String>,
    /// Row-major 3×4 object → world transform (default identity).
    pub transform: Option<[[f32; 4]; 3]>,
    /// Added to the transform's translation.
    pub translate: Option<[f32; 3]>,
    /// InstanceID (default: the instance's index).
    pub id: Option<u32>,
    /// InstanceMask (default 0xFF).
    pub mask: Option<u32>,
    /// InstanceContributionToHitGroupIndex.
    pub contribution: Option<u32>,
    /// "cull_disable", "front_ccw", "force_opaque", "force_non_opaque".
    #[serde(default)]
    pub flags: Vec<String>,
}

/// `[camera]`
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraSpec {
    /// Eye position.
    pub position: [f32; 3],
    /// Point looked at.
    pub look_at: [f32; 3],
    /// Up direction.
    pub up: [f32; 3],
    /// Vertical field of view in degrees.
    pub vfov: f32,
    /// Place the camera so that the scene's bounds fill the view (along `position − look_at`,
    /// or −z when they are equal), keeping `up` and `vfov`.
    #[serde(default)]
    pub auto: bool,
    /// Which cbuffer fields receive the position, the U, V, W basis and the inverse
    /// view-projection matrix.
    pub fields: Option<CameraFields>,
    /// Near plane distance of the projection (default 0.01).
    pub near: Option<f32>,
    /// Far plane distance of the projection (default 1000).
    pub far: Option<f32>,
}

/// Names of the cbuffer fields a camera fills.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraFields {
    /// float3 eye position (default `wsCamPos`).
    pub position: Option<String>,
    /// float3 right vector scaled by tan(vfov/2)·aspect (default `wsCamU`).
    pub u: Option<String>,
    /// float3 up vector scaled by tan(vfov/2) (default `wsCamV`).
    pub v: Option<String>,
    /// float3 forward vector (default `wsCamW`).
    pub w: Option<String>,
    /// float4x4 inverse view-projection, row-vector convention (default `projectionToWorld`).
    pub inverse_view_projection: Option<String>,
}

/// `[output]`
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// The RWTexture2D to save (default: the first one).
    pub texture: Option<String>,
    /// The PNG to write when `-o` is not given.
    pub file: Option<String>,
}

/// Parses a run file.
pub fn parse(text: &str) -> Result<RunFile, String> {
    toml::from_str(text).map_err(|e| e.to_string())
}

/// The numbers of a value (arrays flattened, matrices row by row), each as a float and, when
/// it is one, an exact integer (booleans are 0 and 1).
pub fn value_numbers(v: &toml::Value) -> Result<Vec<(f64, Option<i128>)>, String> {
    match v {
        toml::Value::Float(f) => Ok(vec![(*f, None)]),
        toml::Value::Integer(i) => Ok(vec![(*i as f64, Some(*i as i128))]),
        toml::Value::Boolean(b) => Ok(vec![(*b as u8 as f64, Some(*b as i128))]),
        toml::Value::Array(a) => {
            let mut out = Vec::new();
            for x in a {
                out.extend(value_numbers(x)?);
            }
            Ok(out)
        }
        other => Err(format!(
            "expected a number or an array of numbers, found {}",
            other.type_str()
        )),
    }
}

/// The 32-bit words of a cbuffer value: floats become f32 bits, integers u32 (or i32) bits.
pub fn value_words(v: &toml::Value) -> Result<Vec<u32>, String> {
    match v {
        toml::Value::Float(f) => Ok(vec![(*f as f32).to_bits()]),
        toml::Value::Integer(i) => {
            if *i < i32::MIN as i64 || *i > u32::MAX as i64 {
                return Err(format!("{i} does not fit in 32 bits"));
            }
            Ok(vec![*i as u32])
        }
        toml::Value::Boolean(b) => Ok(vec![*b as u32]),
        // Matrices are written as arrays of rows: flattened row by row.
        toml::Value::Array(a) => {
            let mut out = Vec::new();
            for x in a {
                out.extend(value_words(x)?);
            }
            Ok(out)
        }
        other => Err(format!(
            "expected a number or an array of numbers, found {}",
            other.type_str()
        )),
    }
}
