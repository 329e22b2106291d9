//! What a compiled library tells the runtime about itself: entry points and resource bindings.

use crate::{EntryFn, Stage};

/// A scalar element type as stored in memory. In a list of the 32-bit words of an element,
/// a 64-bit scalar is its kind (the low word) followed by [`ElemScalar::High`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ElemScalar {
    /// `float`
    Float,
    /// `int`
    Int,
    /// `uint`
    Uint,
    /// `bool` (4 bytes)
    Bool,
    /// `int64_t` (8 bytes)
    Int64,
    /// `uint64_t` (8 bytes)
    Uint64,
    /// `double` (8 bytes)
    Double,
    /// The high word of the 64-bit scalar before it (word lists only).
    High,
    /// A padding word that holds no value (word lists only).
    Pad,
}

impl ElemScalar {
    /// The kinds that hold a value, in declaration order (`as u32` indexes this).
    pub const VALUES: &'static [ElemScalar] = &[
        ElemScalar::Float,
        ElemScalar::Int,
        ElemScalar::Uint,
        ElemScalar::Bool,
        ElemScalar::Int64,
        ElemScalar::Uint64,
        ElemScalar::Double,
    ];

    /// 32-bit words one scalar takes (`High` and `Pad` are one word each of another scalar or
    /// of padding).
    pub fn words(self) -> u32 {
        match self {
            ElemScalar::Int64 | ElemScalar::Uint64 | ElemScalar::Double => 2,
            _ => 1,
        }
    }

    /// The HLSL spelling.
    pub fn hlsl(self) -> &'static str {
        match self {
            ElemScalar::Float => "float",
            ElemScalar::Int => "int",
            ElemScalar::Uint => "uint",
            ElemScalar::Bool => "bool",
            ElemScalar::Int64 => "int64_t",
            ElemScalar::Uint64 => "uint64_t",
            ElemScalar::Double => "double",
            ElemScalar::High | ElemScalar::Pad => "(padding)",
        }
    }
}

/// A scalar or vector element: `float4`, `uint`, …
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ElemType {
    /// The scalar kind.
    pub scalar: ElemScalar,
    /// 1 to 4 components.
    pub components: u8,
}

impl ElemType {
    /// Bytes in memory (4 per component, 8 for 64-bit kinds).
    pub fn size(self) -> u32 {
        4 * self.scalar.words() * self.components as u32
    }

    /// The HLSL spelling.
    pub fn hlsl(self) -> String {
        let s = self.scalar.hlsl();
        if self.components == 1 {
            s.to_string()
        } else {
            format!("{s}{}", self.components)
        }
    }
}

/// One field of a constant buffer, at its packed offset.
#[derive(Clone, Debug, PartialEq)]
pub struct CBufferField {
    /// The field name (a global name in HLSL); members of arrays and structs appear as their
    /// own fields: `lights[1].color`.
    pub name: String,
    /// Byte offset under the cbuffer packing rules.
    pub offset: u32,
    /// The scalar kind and the components of one row (for a matrix: its columns).
    pub ty: ElemType,
    /// Rows: 1 for scalars and vectors.
    pub rows: u32,
    /// A matrix stored `row_major` (one register per row) instead of `column_major`.
    pub row_major: bool,
}

impl CBufferField {
    /// Values the field takes, in HLSL order (a matrix row by row).
    pub fn values(&self) -> usize {
        (self.rows * self.ty.components as u32) as usize
    }

    /// 32-bit words the field takes (two a value for 64-bit kinds).
    pub fn words(&self) -> usize {
        self.values() * self.ty.scalar.words() as usize
    }

    /// The byte offset of each of its 32-bit words, in HLSL order.
    pub fn word_offsets(&self) -> Vec<u32> {
        if self.rows == 1 {
            return (0..self.ty.components as u32 * self.ty.scalar.words())
                .map(|i| self.offset + 4 * i)
                .collect();
        }
        let mut out = Vec::new();
        for i in 0..self.rows {
            for j in 0..self.ty.components as u32 {
                out.push(
                    self.offset
                        + if self.row_major {
                            i * 16 + j * 4
                        } else {
                            j * 16 + i * 4
                        },
                );
            }
        }
        out
    }

    /// The HLSL type.
    pub fn hlsl(&self) -> String {
        if self.rows == 1 {
            self.ty.hlsl()
        } else {
            let s = ElemType {
                components: 1,
                ..self.ty
            }
            .hlsl();
            format!("{s}{}x{}", self.rows, self.ty.components)
        }
    }
}

/// What a binding slot holds.
#[derive(Clone, Debug, PartialEq)]
pub enum BindingKind {
    /// A constant buffer with its packed layout.
    ConstantBuffer {
        /// Size in bytes (rounded up to 16).
        size: u32,
        /// Fields in declaration order.
        fields: Vec<CBufferField>,
    },
    /// `RaytracingAccelerationStructure`
    AccelerationStructure,
    /// `RWTexture2D<T>`
    RwTexture2D {
        /// The texel type.
        texel: ElemType,
    },
    /// `Texture2D<T>`
    Texture2D {
        /// The texel type.
        texel: ElemType,
    },
    /// `SamplerState`
    Sampler,
    /// `Texture1D<T>`, `Texture2DArray<T>`, `Texture3D<T>` or `TextureCube<T>` (read-only,
    /// sampled): a texture of `depth` layers (array slices, 3D slices, 6 cube faces).
    Texture {
        /// Which kind.
        shape: TextureShape,
        /// The texel type.
        texel: ElemType,
        /// `RWTexture1D`, `RWTexture2DArray`, `RWTexture3D`.
        writable: bool,
    },
    /// `StructuredBuffer<T>`, `Buffer<T>` and their `RW` forms.
    Buffer {
        /// Bytes per element.
        stride: u32,
        /// The scalar kind of each 4-byte word of an element, in memory order.
        words: Vec<ElemScalar>,
        /// Writable from shaders.
        writable: bool,
        /// The HLSL type, for messages.
        hlsl: String,
        /// The element's structure (for dumps that keep vectors and struct fields apart).
        shape: ElemShape,
    },
    /// `ByteAddressBuffer` / `RWByteAddressBuffer`
    ByteAddressBuffer {
        /// Writable from shaders.
        writable: bool,
    },
}

/// The structure of a buffer element, laid out C-like in 4-byte words with natural alignment
/// (padding only where 64-bit members need it).
#[derive(Clone, Debug, PartialEq)]
pub enum ElemShape {
    /// One value.
    Scalar(ElemScalar),
    /// `n` values.
    Vector(ElemScalar, u32),
    /// `rows × columns` values, row by row.
    Matrix(ElemScalar, u32, u32),
    /// `rows × columns` values stored column by column (a buffer's default, as in DXC); values
    /// are still given and shown row by row.
    MatrixColumns(ElemScalar, u32, u32),
    /// `n` elements.
    Array(Box<ElemShape>, u32),
    /// Named fields in order; padding appears as fields named "" of shape [`ElemShape::Pad`].
    Struct(Vec<(String, ElemShape)>),
    /// Words of padding.
    Pad(u32),
}

impl ElemShape {
    /// Words of one element.
    pub fn words(&self) -> usize {
        let w = |k: &ElemScalar| k.words() as usize;
        match self {
            ElemShape::Scalar(k) => w(k),
            ElemShape::Vector(k, n) => w(k) * *n as usize,
            ElemShape::Matrix(k, r, c) | ElemShape::MatrixColumns(k, r, c) => {
                w(k) * (*r * *c) as usize
            }
            ElemShape::Array(e, n) => e.words() * *n as usize,
            ElemShape::Struct(f) => f.iter().map(|(_, s)| s.words()).sum(),
            ElemShape::Pad(n) => *n as usize,
        }
    }

    /// The kind of each word of one element, in memory order (64-bit scalars as their kind and
    /// [`ElemScalar::High`], padding as [`ElemScalar::Pad`]).
    pub fn word_kinds(&self) -> Vec<ElemScalar> {
        let mut out = Vec::new();
        self.push_word_kinds(&mut out);
        out
    }

    fn push_word_kinds(&self, out: &mut Vec<ElemScalar>) {
        let scalar = |k: ElemScalar, out: &mut Vec<ElemScalar>| {
            out.push(k);
            if k.words() == 2 {
                out.push(ElemScalar::High);
            }
        };
        match self {
            ElemShape::Scalar(k) => scalar(*k, out),
            ElemShape::Vector(k, n) => (0..*n).for_each(|_| scalar(*k, out)),
            ElemShape::Matrix(k, r, c) | ElemShape::MatrixColumns(k, r, c) => {
                (0..*r * *c).for_each(|_| scalar(*k, out))
            }
            ElemShape::Array(e, n) => (0..*n).for_each(|_| e.push_word_kinds(out)),
            ElemShape::Struct(f) => f.iter().for_each(|(_, s)| s.push_word_kinds(out)),
            ElemShape::Pad(n) => out.extend(std::iter::repeat_n(ElemScalar::Pad, *n as usize)),
        }
    }
}

impl ElemShape {
    /// Values of one element (padding left out).
    pub fn values(&self) -> usize {
        match self {
            ElemShape::Scalar(_) => 1,
            ElemShape::Vector(_, n) => *n as usize,
            ElemShape::Matrix(_, r, c) | ElemShape::MatrixColumns(_, r, c) => (*r * *c) as usize,
            ElemShape::Array(e, n) => e.values() * *n as usize,
            ElemShape::Struct(f) => f.iter().map(|(_, s)| s.values()).sum(),
            ElemShape::Pad(_) => 0,
        }
    }

    /// For each value in memory order, its index in HLSL order (they differ in column-major
    /// matrices only).
    pub fn memory_order(&self) -> Vec<usize> {
        let mut out = Vec::new();
        self.push_order(0, &mut out);
        out
    }

    fn push_order(&self, base: usize, out: &mut Vec<usize>) {
        match self {
            ElemShape::MatrixColumns(_, r, c) => {
                let (r, c) = (*r as usize, *c as usize);
                for j in 0..c {
                    for i in 0..r {
                        out.push(base + i * c + j);
                    }
                }
            }
            ElemShape::Array(e, n) => {
                let per = e.values();
                for i in 0..*n as usize {
                    e.push_order(base + i * per, out);
                }
            }
            ElemShape::Struct(f) => {
                let mut b = base;
                for (_, s) in f {
                    s.push_order(b, out);
                    b += s.values();
                }
            }
            s => out.extend(base..base + s.values()),
        }
    }
}

/// A DXR state-object subobject declared at library scope
/// (`TriangleHitGroup MyHitGroup = { "", "MyClosestHit" };`).
#[derive(Clone, Debug, PartialEq)]
pub struct Subobject {
    /// The subobject type: `TriangleHitGroup`, `RaytracingShaderConfig`, …
    pub kind: String,
    /// The declared name.
    pub name: String,
    /// The initializer's strings and numbers, in order.
    pub args: Vec<SubobjectArg>,
}

/// One value of a subobject initializer.
#[derive(Clone, Debug, PartialEq)]
pub enum SubobjectArg {
    /// A string (adjacent literals joined).
    Str(String),
    /// An integer.
    Int(i64),
}

/// The subobject types DXR defines (HLSL subobject declarations in DXIL libraries).
pub const SUBOBJECT_TYPES: &[&str] = &[
    "StateObjectConfig",
    "GlobalRootSignature",
    "LocalRootSignature",
    "SubobjectToExportsAssociation",
    "RaytracingShaderConfig",
    "RaytracingPipelineConfig",
    "RaytracingPipelineConfig1",
    "TriangleHitGroup",
    "ProceduralPrimitiveHitGroup",
];

/// Texture kinds beyond `Texture2D`, all stored as layers of 2D images.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TextureShape {
    /// `Texture1D`: height 1, one layer.
    Tex1D,
    /// `Texture2DArray`: one layer per array slice.
    Tex2DArray,
    /// `Texture3D`: one layer per depth slice.
    Tex3D,
    /// `TextureCube`: six square faces in the order +X, −X, +Y, −Y, +Z, −Z.
    Cube,
    /// `Texture1DArray`: height 1, one layer per slice.
    Tex1DArray,
    /// `TextureCubeArray`: six faces per cube, cube after cube.
    CubeArray,
    /// `Texture2DMS`: one layer per sample (a bound 2D texture has one sample).
    Tex2DMS,
}

impl TextureShape {
    /// The HLSL type name.
    pub fn hlsl(self) -> &'static str {
        match self {
            TextureShape::Tex1D => "Texture1D",
            TextureShape::Tex2DArray => "Texture2DArray",
            TextureShape::Tex3D => "Texture3D",
            TextureShape::Cube => "TextureCube",
            TextureShape::Tex1DArray => "Texture1DArray",
            TextureShape::CubeArray => "TextureCubeArray",
            TextureShape::Tex2DMS => "Texture2DMS",
        }
    }

    /// Every shape.
    pub const ALL: [TextureShape; 7] = [
        TextureShape::Tex1D,
        TextureShape::Tex2DArray,
        TextureShape::Tex3D,
        TextureShape::Cube,
        TextureShape::Tex1DArray,
        TextureShape::CubeArray,
        TextureShape::Tex2DMS,
    ];

    /// Whether texels are addressed along x only (1D kinds).
    pub fn one_dimensional(self) -> bool {
        matches!(self, TextureShape::Tex1D | TextureShape::Tex1DArray)
    }

    /// Whether it is a cube kind (sampled by direction, no `Load`).
    pub fn cube(self) -> bool {
        matches!(self, TextureShape::Cube | TextureShape::CubeArray)
    }
}

/// A `register(xN, spaceM)` assignment.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Register {
    /// `t`, `u`, `b` or `s`.
    pub class: char,
    /// N
    pub index: u32,
    /// M (0 when not written).
    pub space: u32,
}

/// One resource the library declares, at its binding slot.
#[derive(Clone, Debug, PartialEq)]
pub struct Binding {
    /// Index into the [`crate::ResourceDesc`] array.
    pub slot: u32,
    /// The HLSL name.
    pub name: String,
    /// What it holds.
    pub kind: BindingKind,
    /// The explicit register, if any.
    pub register: Option<Register>,
}

/// The layout of a payload or attribute struct.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StructLayoutInfo {
    /// The struct's name.
    pub name: String,
    /// Size in bytes (scalars count 4 bytes each, as DXR counts them).
    pub size: u32,
    /// A hash of the layout, compared between TraceRay callers and callees.
    pub type_id: u32,
}

/// A compiled entry point.
#[derive(Clone, Debug)]
pub struct EntryPoint {
    /// The export name.
    pub name: String,
    /// The stage from `[shader("…")]`.
    pub stage: Stage,
    /// The payload (AH/CH/MS) or callable parameter (CL) struct.
    pub payload: Option<StructLayoutInfo>,
    /// The attribute struct (AH/CH).
    pub attributes: Option<StructLayoutInfo>,
    /// `[numthreads(x, y, z)]` of a compute entry (`[1, 1, 1]` for ray-tracing stages).
    pub numthreads: [u32; 3],
    /// Bytes of `groupshared` memory each thread group of a compute entry gets (0 otherwise).
    pub groupshared_size: u32,
    /// Whether the threads of a group must run as coroutines that meet at
    /// `…WithGroupSync` barriers; without such barriers they run one after another.
    pub group_sync: bool,
    /// Whether the entry reaches a wave intrinsic that needs the other lanes of its wave: its
    /// threads then run as coroutines that meet at each one.
    pub waves: bool,
    /// Whether a ray-generation entry reaches `dx::MaybeReorderThread`: the threads of a tile
    /// then run as coroutines that are sorted at each one.
    pub reorders: bool,
    /// Whether a ray-generation entry reaches `TraceRay` itself (not through the shaders its
    /// rays run): its threads may then trace their rays in packets
    /// (`DispatchOptions::packets`).
    pub traces: bool,
    /// The shader model its ray-tracing features need, `(6, minor)`: 6.3 for the ray-tracing
    /// stages (6.0 for compute), 6.5 when it reaches a RayQuery, 6.9 with hit objects or a
    /// RayQuery with RAYQUERY_FLAGs.
    pub shader_model: (u32, u32),
    /// `[WaveSize(…)]` of a compute entry: the wave sizes it accepts, `(min, max)`; the
    /// dispatch's wave size is clamped into it.
    pub wave_size: Option<(u32, u32)>,
    /// The native code.
    pub func: EntryFn,
}

/// Everything the runtime needs to know about a compiled library.
#[derive(Clone, Debug, Default)]
pub struct Reflection {
    /// Entry points in source order.
    pub entries: Vec<EntryPoint>,
    /// Resource bindings by slot.
    pub bindings: Vec<Binding>,
    /// The payload types the library's TraceRay calls pass, each once.
    pub trace_payloads: Vec<StructLayoutInfo>,
    /// State-object subobjects the library declares.
    pub subobjects: Vec<Subobject>,
}

impl Reflection {
    /// The entry point named `name`.
    pub fn entry(&self, name: &str) -> Option<&EntryPoint> {
        self.entries.iter().find(|e| e.name == name)
    }

    /// The binding named `name`.
    pub fn binding(&self, name: &str) -> Option<&Binding> {
        self.bindings.iter().find(|b| b.name == name)
    }
}

/// A comparison sampler's function (`D3D12_COMPARISON_FUNC`), in a sampler descriptor's
/// `stride` (0: not a comparison sampler). A sample passes when `reference <op> texel`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
#[allow(missing_docs)]
pub enum Comparison {
    Never = 1,
    Less = 2,
    Equal = 3,
    LessEqual = 4,
    Greater = 5,
    NotEqual = 6,
    GreaterEqual = 7,
    Always = 8,
}

impl Comparison {
    /// Every function, by run-file spelling.
    pub const ALL: &'static [(&'static str, Comparison)] = &[
        ("never", Comparison::Never),
        ("less", Comparison::Less),
        ("equal", Comparison::Equal),
        ("less_equal", Comparison::LessEqual),
        ("greater", Comparison::Greater),
        ("not_equal", Comparison::NotEqual),
        ("greater_equal", Comparison::GreaterEqual),
        ("always", Comparison::Always),
    ];

    /// The function with this code.
    pub fn from_u32(v: u32) -> Option<Comparison> {
        Comparison::ALL
            .iter()
            .map(|(_, c)| *c)
            .find(|c| *c as u32 == v)
    }

    /// Whether `reference <op> texel` holds.
    pub fn passes(self, reference: f32, texel: f32) -> bool {
        match self {
            Comparison::Never => false,
            Comparison::Less => reference < texel,
            Comparison::Equal => reference == texel,
            Comparison::LessEqual => reference <= texel,
            Comparison::Greater => reference > texel,
            Comparison::NotEqual => reference != texel,
            Comparison::GreaterEqual => reference >= texel,
            Comparison::Always => true,
        }
    }
}
