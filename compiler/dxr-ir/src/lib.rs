//! The project's typed IR: what sema produces and codegen consumes. Data only, plus a printer.
//!
//! # Semantics
//! - A [`Module`] holds structs, globals (resources and constant-buffer fields), functions and the
//!   entry points that name them.
//! - A [`Function`] owns an arena of typed expressions. Expressions form trees: every [`ExprId`] is
//!   used by exactly one parent (an expression or a statement), and it is evaluated when that
//!   statement executes. Expressions have no side effects; a [`ExprKind::Load`] reads its place at
//!   that moment.
//! - Side effects are statements: stores, calls, `TraceRay`, texture writes, control flow.
//! - Values of scalar and vector type flow through expressions. Structs and arrays live only in
//!   places (locals, parameters, globals) and move with [`Stmt::Copy`].
//! - All operand types are already unified by sema: a binary operator's operands have the result
//!   type (comparisons: the operand type, result bool), so codegen needs no conversion rules.

mod print;
mod verify;

pub use dxr_diag::Span;
pub use print::print_module;
pub use verify::{verify, VerifyError};

/// A scalar kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ScalarKind {
    /// `bool` (4 bytes in memory)
    Bool,
    /// `int` (32-bit, two's complement)
    Int,
    /// `uint` (32-bit)
    Uint,
    /// `float` (IEEE binary32)
    Float,
    /// `int64_t` (64-bit, two's complement)
    Int64,
    /// `uint64_t` (64-bit)
    Uint64,
    /// `double` (IEEE binary64)
    Double,
}

impl ScalarKind {
    /// The kind as the runtime sees it in memory.
    pub fn elem(self) -> dxr_abi::ElemScalar {
        use dxr_abi::ElemScalar as E;
        match self {
            ScalarKind::Float => E::Float,
            ScalarKind::Int => E::Int,
            ScalarKind::Uint => E::Uint,
            ScalarKind::Bool => E::Bool,
            ScalarKind::Double => E::Double,
            ScalarKind::Int64 => E::Int64,
            ScalarKind::Uint64 => E::Uint64,
        }
    }

    /// The HLSL name.
    pub fn name(self) -> &'static str {
        match self {
            ScalarKind::Bool => "bool",
            ScalarKind::Int => "int",
            ScalarKind::Uint => "uint",
            ScalarKind::Float => "float",
            ScalarKind::Int64 => "int64_t",
            ScalarKind::Uint64 => "uint64_t",
            ScalarKind::Double => "double",
        }
    }

    /// Whether this is an integer kind of either width.
    pub fn is_integer(self) -> bool {
        matches!(
            self,
            ScalarKind::Int | ScalarKind::Uint | ScalarKind::Int64 | ScalarKind::Uint64
        )
    }

    /// Whether this is a signed integer kind.
    pub fn is_signed(self) -> bool {
        matches!(self, ScalarKind::Int | ScalarKind::Int64)
    }

    /// Whether this is `float` or `double`.
    pub fn is_float(self) -> bool {
        matches!(self, ScalarKind::Float | ScalarKind::Double)
    }

    /// Whether this is one of the 64-bit kinds.
    pub fn is_64bit(self) -> bool {
        matches!(
            self,
            ScalarKind::Int64 | ScalarKind::Uint64 | ScalarKind::Double
        )
    }

    /// Bytes in memory.
    pub fn size(self) -> u32 {
        if self.is_64bit() {
            8
        } else {
            4
        }
    }
}

/// Index of a struct in [`Module::structs`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct StructId(pub u32);
/// Index of a global in [`Module::globals`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct GlobalId(pub u32);
/// Index of a function in [`Module::functions`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FuncId(pub u32);
/// Index of a local in [`Function::locals`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct LocalId(pub u32);
/// Index of an expression in [`Function::exprs`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ExprId(pub u32);

/// A resource type.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum ResourceType {
    /// `RaytracingAccelerationStructure`
    AccelerationStructure,
    /// `RWTexture2D<T>` with a scalar or vector texel.
    RwTexture2D(ScalarKind, u8),
    /// `Texture2D<T>` (read-only, sampled).
    Texture2D(ScalarKind, u8),
    /// `Texture1D`, `Texture2DArray`, `Texture3D`, `TextureCube` (read-only, sampled), and
    /// with `true` the writable `RWTexture1D`, `RWTexture2DArray`, `RWTexture3D`.
    Texture(dxr_abi::TextureShape, ScalarKind, u8, bool),
    /// `SamplerState`
    Sampler,
    /// `StructuredBuffer<T>`, `RWStructuredBuffer<T>`, `Buffer<T>`, `RWBuffer<T>`: an array of
    /// elements packed C-style (4-byte alignment, no padding), bounds-checked.
    Buffer {
        /// The element type.
        elem: Box<Type>,
        /// `RW…`
        writable: bool,
        /// `StructuredBuffer` (as opposed to a typed `Buffer`).
        structured: bool,
        /// `AppendStructuredBuffer` / `ConsumeStructuredBuffer` (written, read through the
        /// hidden counter only).
        stream: Stream,
    },
    /// `ByteAddressBuffer` / `RWByteAddressBuffer`: bytes addressed in multiples of 4.
    ByteAddress {
        /// `RWByteAddressBuffer`
        writable: bool,
    },
}

/// What kind of structured buffer a stream of elements is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Stream {
    /// Indexed by element (`StructuredBuffer`, `RWStructuredBuffer`, typed buffers).
    #[default]
    Indexed,
    /// `AppendStructuredBuffer<T>`: `Append(value)` only.
    Append,
    /// `ConsumeStructuredBuffer<T>`: `Consume()` only.
    Consume,
}

/// What `ExprKind::ResourceInfo` reads from a resource descriptor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ResourceInfo {
    /// Width in texels, or element count.
    Width,
    /// Height in texels.
    Height,
    /// Layers (array slices, 3D depth, cube faces).
    Depth,
    /// Cubes of a cube array (layers / 6).
    Cubes,
    /// Bytes per element.
    Stride,
    /// Size in bytes.
    Bytes,
}

/// A type.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub enum Type {
    /// No value.
    #[default]
    Void,
    /// A scalar.
    Scalar(ScalarKind),
    /// A vector of 2 to 4 components (`float1` is the scalar).
    Vector(ScalarKind, u8),
    /// A matrix with rows × columns, each 1 to 4. In private memory (locals, payloads) it is
    /// stored row by row; constant buffers use the declared packing.
    Matrix(ScalarKind, u8, u8),
    /// A struct.
    Struct(StructId),
    /// A fixed-size array.
    Array(Box<Type>, u32),
    /// A resource (only in globals).
    Resource(ResourceType),
    /// `RayQuery<FLAGS, QUERY_FLAGS>`: a handle to a query owned by the invocation; assignment
    /// copies the handle, so copies share one state (DXR's reference semantics). The value is
    /// the ray flags with the RAYQUERY_FLAGs (SM 6.9) shifted to bit 16.
    RayQuery(u32),
}

impl Type {
    /// `float`
    pub const FLOAT: Type = Type::Scalar(ScalarKind::Float);
    /// `uint`
    pub const UINT: Type = Type::Scalar(ScalarKind::Uint);
    /// `int`
    pub const INT: Type = Type::Scalar(ScalarKind::Int);
    /// `bool`
    pub const BOOL: Type = Type::Scalar(ScalarKind::Bool);

    /// A scalar (`n == 1`) or vector type.
    pub fn vec(kind: ScalarKind, n: u8) -> Type {
        if n == 1 {
            Type::Scalar(kind)
        } else {
            Type::Vector(kind, n)
        }
    }

    /// The scalar kind of a scalar or vector.
    pub fn scalar_kind(&self) -> Option<ScalarKind> {
        match self {
            Type::Scalar(k) | Type::Vector(k, _) | Type::Matrix(k, _, _) => Some(*k),
            _ => None,
        }
    }

    /// Components of a scalar (1) or vector.
    pub fn components(&self) -> Option<u8> {
        match self {
            Type::Scalar(_) => Some(1),
            Type::Vector(_, n) => Some(*n),
            _ => None,
        }
    }

    /// Whether values of this type flow through expressions (scalars, vectors, matrices,
    /// RayQuery handles).
    pub fn is_value(&self) -> bool {
        matches!(
            self,
            Type::Scalar(_) | Type::Vector(..) | Type::Matrix(..) | Type::RayQuery(_)
        )
    }

    /// Rows and columns of a matrix.
    pub fn matrix_dims(&self) -> Option<(u8, u8)> {
        match self {
            Type::Matrix(_, r, c) => Some((*r, *c)),
            _ => None,
        }
    }
}

/// A struct definition.
#[derive(Clone, Debug, PartialEq)]
pub struct StructDef {
    /// The name.
    pub name: String,
    /// Fields in order.
    pub fields: Vec<(String, Type)>,
}

/// What a global is.
#[derive(Clone, Debug, PartialEq)]
pub enum GlobalKind {
    /// A resource at a binding slot.
    Resource {
        /// The slot in the resource table.
        slot: u32,
        /// Its type.
        ty: ResourceType,
    },
    /// A read-only member of a constant buffer.
    CBufferField {
        /// The constant buffer's slot.
        slot: u32,
        /// Byte offset under cbuffer packing.
        offset: u32,
        /// The member's type.
        ty: Type,
        /// For matrices: `row_major` packing (each row in its own 16-byte register) instead of
        /// the default `column_major`.
        row_major: bool,
    },
    /// A `static` global: private to each shader invocation, at `offset` in its statics block
    /// (private layout), initialised by [`Module::static_init`] when the entry point starts.
    Static {
        /// Byte offset in the statics block.
        offset: u32,
        /// The type.
        ty: Type,
    },
    /// A `static const` aggregate whose initializer is a constant expression: one read-only copy
    /// per compiled library at `offset` in its constant block, computed once at compile time by
    /// [`Module::const_init`].
    Constant {
        /// Byte offset in the constant block.
        offset: u32,
        /// The type.
        ty: Type,
    },
    /// A `groupshared` global of a compute shader: one copy per thread group, at `offset` in
    /// the group's block (private layout), zeroed when the group starts.
    GroupShared {
        /// Byte offset in the group-shared block.
        offset: u32,
        /// The type.
        ty: Type,
    },
}

/// A module-scope variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Global {
    /// The name.
    pub name: String,
    /// What it is.
    pub kind: GlobalKind,
}

/// How a parameter is passed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamKind {
    /// Copied in; the callee owns a copy.
    In,
    /// Copied out after the call.
    Out,
    /// Copied in and out.
    InOut,
}

/// A function parameter. Entry parameters (payload, attributes) are passed by pointer.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The name.
    pub name: String,
    /// The type.
    pub ty: Type,
    /// How it is passed.
    pub kind: ParamKind,
}

/// A local variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Local {
    /// The source name (temporaries start with `$`).
    pub name: String,
    /// The type.
    pub ty: Type,
}

/// A literal scalar.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Literal {
    /// `bool`
    Bool(bool),
    /// `int`
    Int(i32),
    /// `uint`
    Uint(u32),
    /// `float`
    Float(f32),
    /// `int64_t`
    Int64(i64),
    /// `uint64_t`
    Uint64(u64),
    /// `double`
    Double(f64),
}

/// Unary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnaryOp {
    /// Arithmetic negation.
    Neg,
    /// Logical not (bool).
    Not,
    /// Bitwise not (integers).
    BitNot,
}

/// Binary operators. Operands share one type; comparisons produce bool of the same shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum BinaryOp {
    Add,
    Sub,
    Mul,
    Div,
    Rem,
    Shl,
    Shr,
    And,
    Or,
    Xor,
    LogicalAnd,
    LogicalOr,
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
}

impl BinaryOp {
    /// Whether the result is bool.
    pub fn is_comparison(self) -> bool {
        use BinaryOp::*;
        matches!(self, Eq | Ne | Lt | Le | Gt | Ge)
    }

    /// The printer's name.
    pub fn name(self) -> &'static str {
        use BinaryOp::*;
        match self {
            Add => "add",
            Sub => "sub",
            Mul => "mul",
            Div => "div",
            Rem => "rem",
            Shl => "shl",
            Shr => "shr",
            And => "and",
            Or => "or",
            Xor => "xor",
            LogicalAnd => "land",
            LogicalOr => "lor",
            Eq => "eq",
            Ne => "ne",
            Lt => "lt",
            Le => "le",
            Gt => "gt",
            Ge => "ge",
        }
    }
}

macro_rules! math_fns {
    ($($(#[$doc:meta])* $v:ident = $name:literal,)*) => {
        /// Pure math intrinsics, componentwise unless stated. Exact definitions follow the fact
        /// sheet §9.6 (DXC's lowering); `spec/hlsl-subset.md` lists them.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum MathFn {
            $($(#[$doc])* $v,)*
        }

        impl MathFn {
            /// Every math intrinsic.
            pub const ALL: &'static [MathFn] = &[$(MathFn::$v,)*];

            /// The HLSL name.
            pub fn name(self) -> &'static str {
                match self {
                    $(MathFn::$v => $name,)*
                }
            }
        }
    };
}

math_fns! {
    /// `dot(a, b)` → scalar, summed in component order
    Dot = "dot",
    /// `normalize(v)` = v * (1 / sqrt(dot(v, v)))
    Normalize = "normalize",
    /// `length(v)` = sqrt(dot(v, v)) → scalar
    Length = "length",
    /// `distance(a, b)` = length(a − b)
    Distance = "distance",
    /// `cross(a, b)` (float3)
    Cross = "cross",
    /// `reflect(i, n)` = i − 2·dot(i, n)·n
    Reflect = "reflect",
    /// `refract(i, n, eta)`
    Refract = "refract",
    /// `sqrt`
    Sqrt = "sqrt",
    /// `rsqrt(x)` = 1 / sqrt(x)
    Rsqrt = "rsqrt",
    /// `rcp(x)` = 1 / x
    Rcp = "rcp",
    /// `abs` (float or int)
    Abs = "abs",
    /// `sign` → int: (0 < x) − (x < 0)
    Sign = "sign",
    /// `min` (float: the non-NaN operand)
    Min = "min",
    /// `max` (float: the non-NaN operand)
    Max = "max",
    /// `clamp(x, lo, hi)` = min(max(x, lo), hi)
    Clamp = "clamp",
    /// `saturate` = min(1, max(0, x)), NaN → 0
    Saturate = "saturate",
    /// `floor`
    Floor = "floor",
    /// `ceil`
    Ceil = "ceil",
    /// `trunc`
    Trunc = "trunc",
    /// `round` (to nearest even)
    Round = "round",
    /// `frac(x)` = x − floor(x)
    Frac = "frac",
    /// `fmod(x, y)` (sign of x)
    Fmod = "fmod",
    /// `lerp(x, y, s)` = x + s·(y − x)
    Lerp = "lerp",
    /// `mad(a, b, c)` = a·b + c (not fused)
    Mad = "mad",
    /// `fma(a, b, c)` = a·b + c rounded once (`double` only)
    Fma = "fma",
    /// `step(y, x)` = x < y ? 0 : 1
    Step = "step",
    /// `smoothstep(a, b, x)`
    Smoothstep = "smoothstep",
    /// `degrees`
    Degrees = "degrees",
    /// `radians`
    Radians = "radians",
    /// `sin`
    Sin = "sin",
    /// `cos`
    Cos = "cos",
    /// `tan`
    Tan = "tan",
    /// `asin`
    Asin = "asin",
    /// `acos`
    Acos = "acos",
    /// `atan`
    Atan = "atan",
    /// `atan2(y, x)`
    Atan2 = "atan2",
    /// `sinh`
    Sinh = "sinh",
    /// `cosh`
    Cosh = "cosh",
    /// `tanh`
    Tanh = "tanh",
    /// `exp(x)` = exp2(x · log2(e))
    Exp = "exp",
    /// `exp2`
    Exp2 = "exp2",
    /// `log(x)` = log2(x) · ln 2
    Log = "log",
    /// `log2`
    Log2 = "log2",
    /// `log10(x)` = log2(x) · (ln 2 / ln 10)
    Log10 = "log10",
    /// `pow(x, y)` = exp2(y · log2(x)); pow(x < 0, y) and pow(0, 0) are NaN
    Pow = "pow",
    /// `isnan` → bool
    IsNan = "isnan",
    /// `isinf` → bool
    IsInf = "isinf",
    /// `isfinite` → bool
    IsFinite = "isfinite",
    /// `any(x)` → bool scalar
    Any = "any",
    /// `all(x)` → bool scalar
    All = "all",
    /// `countbits` → uint
    Countbits = "countbits",
    /// `reversebits` → uint
    Reversebits = "reversebits",
    /// `firstbithigh` → uint (0xFFFFFFFF when none)
    Firstbithigh = "firstbithigh",
    /// `firstbitlow` → uint (0xFFFFFFFF when none)
    Firstbitlow = "firstbitlow",
    /// `asuint` (bit reinterpretation)
    Asuint = "asuint",
    /// `asint` (bit reinterpretation)
    Asint = "asint",
    /// `asfloat` (bit reinterpretation)
    Asfloat = "asfloat",
    /// `f32tof16` → uint (round toward zero, clamp to ±65504)
    F32tof16 = "f32tof16",
    /// `f16tof32` → float
    F16tof32 = "f16tof32",
    /// `mul(a, b)`: scalar scaling, dot product, vector × matrix, matrix × vector or matrix
    /// product, by the operand shapes (fact sheet §9.5)
    Mul = "mul",
    /// `transpose(m)`
    Transpose = "transpose",
    /// `determinant(m)` of a square float matrix (Laplace expansion along the first row)
    Determinant = "determinant",
    /// `faceforward(n, i, ng)` = dot(i, ng) < 0 ? n : −n
    Faceforward = "faceforward",
    /// `ldexp(x, e)` = x · exp2(e)
    Ldexp = "ldexp",
    /// The mantissa of `frexp(x, out e)`: in [0.5, 1) with x's sign; 0 for 0 and denormals
    Frexp = "frexp",
    /// The exponent of `frexp` (internal: sema writes it to the out argument)
    FrexpExponent = "$frexp_exponent",
}

/// Where a value lives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlaceRoot {
    /// A local of the current function.
    Local(LocalId),
    /// A parameter of the current function.
    Param(u32),
    /// A global (constant-buffer fields are read-only).
    Global(GlobalId),
}

/// One step from a place into a part of it.
#[derive(Clone, Debug, PartialEq)]
pub enum PlaceElem {
    /// A struct field by index.
    Field(u32),
    /// An array element (bounds-checked: out-of-range reads give 0, writes are dropped).
    Index(ExprId),
    /// Vector components: a read swizzle, or a write mask with distinct components.
    Components(Vec<u8>),
    /// A texel of a `RWTexture2D` by its `uint2` coordinate (first step from the texture;
    /// atomics only, bounds-checked like other accesses).
    Texel(ExprId),
    /// The struct viewed as its base struct (`struct D : B`): the same memory, since a derived
    /// struct starts with its base's fields.
    Base(StructId),
    /// A vector component chosen at run time (`v[i]`; last in a path; out of range: reads give
    /// 0, writes are dropped).
    Lane(ExprId),
    /// The 32-bit word at a byte offset of a byte-address buffer (first step from it; atomics
    /// only, bounds-checked).
    Byte(ExprId),
}

/// An lvalue path.
#[derive(Clone, Debug, PartialEq)]
pub struct Place {
    /// The variable.
    pub root: PlaceRoot,
    /// Steps into it.
    pub path: Vec<PlaceElem>,
}

impl Place {
    /// The whole of `root`.
    pub fn root(root: PlaceRoot) -> Place {
        Place { root, path: vec![] }
    }
}

/// An expression node.
#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// A constant.
    Literal(Literal),
    /// Reads a place of scalar or vector type.
    Load(Place),
    /// Builds a vector from scalars and vectors whose components add up to the result's.
    Compose(Vec<ExprId>),
    /// Repeats a scalar into every component.
    Splat(ExprId),
    /// Picks components of a vector (or of a scalar, with pattern `[0, 0, …]`).
    Swizzle(ExprId, Vec<u8>),
    /// A unary operator.
    Unary(UnaryOp, ExprId),
    /// A binary operator.
    Binary(BinaryOp, ExprId, ExprId),
    /// Converts componentwise to the expression's scalar kind (float→int saturates, NaN → 0).
    Convert(ExprId),
    /// `cond ? accept : reject`, componentwise when `cond` is a vector.
    Select(ExprId, ExprId, ExprId),
    /// A math intrinsic.
    Math(MathFn, Vec<ExprId>),
    /// A DXR system value (an intrinsic of kind `SystemValue`).
    SystemValue(dxr_abi::Intrinsic),
    /// Reads a texel; out-of-range coordinates read 0.
    TextureLoad(GlobalId, ExprId),
    /// The top-left block of a matrix (`(float3x3)m`).
    MatrixResize(ExprId),
    /// A field of a resource's descriptor (for `GetDimensions`), as `uint`.
    ResourceInfo(GlobalId, ResourceInfo),
    /// A resource as a value in memory (a struct field or local of resource type): its binding
    /// slot + 1, as `uint` (0 is the null descriptor).
    ResourceSlot(GlobalId),
    /// Reads the expression's type from a byte-address buffer at a byte address; out of range
    /// reads 0.
    RawLoad(GlobalId, ExprId),
    /// `tex.Gather*(sampler, uv)`: one channel (0–3 for red–alpha) of the four texels that
    /// bilinear filtering at `uv` would blend, in D3D's order: (u0, v1), (u1, v1), (u1, v0),
    /// (u0, v0).
    Gather {
        /// The Texture2D.
        texture: GlobalId,
        /// The SamplerState (its address modes count; its filter does not).
        sampler: GlobalId,
        /// float2 texture coordinates.
        uv: ExprId,
        /// The channel.
        channel: u8,
        /// `GatherCmp*`: the reference value (float) each texel is compared with through the
        /// sampler's comparison function; the results are 1.0 or 0.0.
        compare: Option<ExprId>,
    },
    /// `tex.SampleCmpLevelZero(sampler, uv, reference)`: float, the filtered comparisons.
    SampleCmp {
        /// The Texture2D.
        texture: GlobalId,
        /// The SamplerComparisonState.
        sampler: GlobalId,
        /// float2 texture coordinates.
        uv: ExprId,
        /// The reference value (float).
        compare: ExprId,
    },
    /// `tex.SampleLevel(sampler, uv, lod)`: float4 (or the texel type widened to 4).
    Sample {
        /// The Texture2D.
        texture: GlobalId,
        /// The SamplerState.
        sampler: GlobalId,
        /// float2 texture coordinates.
        uv: ExprId,
        /// Mip level (float).
        lod: ExprId,
    },
}

/// A typed expression with its source span.
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    /// What it computes.
    pub kind: ExprKind,
    /// Its type (scalar or vector).
    pub ty: Type,
    /// Where it came from.
    pub span: Span,
}

/// An argument of a user function call.
#[derive(Clone, Debug, PartialEq)]
pub enum Arg {
    /// An `in` value.
    Value(ExprId),
    /// An `in` struct or array, copied from a place.
    Aggregate(Place),
    /// An `out`/`inout` argument: the callee's parameter is copied back to this place.
    Ref(Place),
}

/// The operands of `TraceRay`.
#[derive(Clone, Debug, PartialEq)]
pub struct TraceRay {
    /// The acceleration structure global.
    pub accel: GlobalId,
    /// `RayFlags`
    pub flags: ExprId,
    /// `InstanceInclusionMask`
    pub mask: ExprId,
    /// `RayContributionToHitGroupIndex`
    pub contribution: ExprId,
    /// `MultiplierForGeometryContributionToHitGroupIndex`
    pub multiplier: ExprId,
    /// `MissShaderIndex`
    pub miss: ExprId,
    /// A place of type `RayDesc`.
    pub ray: Place,
    /// The payload place (a user struct), passed inout.
    pub payload: Place,
    /// The payload struct.
    pub payload_type: StructId,
}

/// A `dx::HitObject` operation that needs the runtime (shader execution reordering): making
/// an object by tracing, from a RayQuery or as a miss; invoking it; reordering at it; setting
/// its record; reading its record's root constants or its attributes. Getters are loads of
/// the object's fields (`dxr_abi::HIT_OBJECT_FIELDS`).
#[derive(Clone, Debug, PartialEq)]
pub struct HitObjectCall {
    /// What it does.
    pub op: dxr_abi::HitObjectOp,
    /// The object (a place of the built-in `dx::HitObject` struct): written by the ops that
    /// make one, read by the others; `None` for `MaybeReorderThread(hint, bits)`.
    pub hit: Option<Place>,
    /// The acceleration structure (`HitObject::TraceRay`).
    pub accel: Option<GlobalId>,
    /// 32-bit arguments in order (`dxr_abi::HitObjectOp` lists them).
    pub args: Vec<ExprId>,
    /// A `RayDesc` place, after the arguments.
    pub ray: Option<Place>,
    /// The payload or attribute struct place, with its type.
    pub data: Option<(Place, StructId)>,
    /// The local that receives a result word (`LoadLocalRootTableConstant`).
    pub result: Option<LocalId>,
}

/// A statement.
#[derive(Clone, Debug, PartialEq)]
pub enum Stmt {
    /// Writes a scalar or vector value to a place.
    Store(Place, ExprId),
    /// Copies a struct or array (`dst = src`).
    Copy(Place, Place),
    /// Zero-fills a place (struct and array locals start zeroed, so no value is ever undefined).
    Zero(Place),
    /// `if`
    If(ExprId, Block, Block),
    /// A loop: `body` runs until a `Break`; `continuing` runs after each iteration and on `Continue`.
    Loop(Block, Block),
    /// Leaves the innermost loop.
    Break,
    /// Goes to the innermost loop's `continuing` block.
    Continue,
    /// Returns, with a value for non-void functions.
    Return(Option<ExprId>),
    /// Returns a struct or array: copies the place into the caller's return slot.
    ReturnAggregate(Place),
    /// Points a resource alias (a global whose slot has `dxr_abi::RESOURCE_ALIAS_BIT`) at
    /// element `index` of the resource array in slots `first .. first + count`; an index out
    /// of range selects the null descriptor.
    BindResource {
        /// The alias's slot.
        alias: u32,
        /// The array's first slot.
        first: u32,
        /// Its elements.
        count: u32,
        /// The element (uint).
        index: ExprId,
    },
    /// Calls a user function; the result (if any) is stored into the local.
    Call(FuncId, Vec<Arg>, Option<LocalId>),
    /// `TraceRay(…)`
    TraceRay(Box<TraceRay>),
    /// `tex[coord] = value`; out-of-range writes are dropped.
    TextureStore(GlobalId, ExprId, ExprId),
    /// `buf.Store*(address, value)` on a RWByteAddressBuffer; out-of-range writes are dropped.
    RawStore(GlobalId, ExprId, ExprId),
    /// `InterlockedAdd`-style atomics on a `uint`/`int` place in a RW buffer; the old value goes
    /// to the optional place.
    Atomic(AtomicOp, Place, ExprId, Option<Place>),
    /// `InterlockedCompareExchange`/`CompareStore`: `place` becomes the second value when it
    /// equals the first; the original goes to the optional place.
    AtomicCompareExchange(Place, ExprId, ExprId, Option<Place>),
    /// `GroupMemoryBarrier()` and the other barriers: orders memory accesses; with `sync`
    /// (`…WithGroupSync`) it also waits until every thread of the group has reached it.
    Barrier {
        /// Whether the group's threads wait for each other.
        sync: bool,
        /// Whether buffer and texture accesses are ordered too (`Device…`, `All…`), not only
        /// `groupshared` ones.
        device: bool,
    },
    /// `printf(format, args…)`: a line of the invocation's log. Each argument is one 64-bit
    /// scalar lane (`int64_t`, `uint64_t` or `double`, as [`dxr_abi::printf`] expects).
    Printf {
        /// Index into [`Module::strings`].
        format: u32,
        /// The lanes, in order.
        args: Vec<ExprId>,
    },
    /// `old = counter; counter += delta` on a structured buffer's hidden counter, atomically
    /// (`IncrementCounter`, `DecrementCounter`, `Append`, `Consume`).
    CounterAdd {
        /// The buffer.
        buffer: GlobalId,
        /// +1 or −1.
        delta: i32,
        /// Receives the counter's value before the change (`uint`).
        old: LocalId,
    },
    /// `IgnoreHit()`: ends the any-hit shader; never returns.
    IgnoreHit,
    /// `AcceptHitAndEndSearch()`: ends the any-hit shader and the search; never returns.
    AcceptHitAndEndSearch,
    /// `result = ReportHit(t, kind, attributes)`.
    ReportHit {
        /// THit
        t: ExprId,
        /// HitKind
        kind: ExprId,
        /// The attribute struct place.
        attributes: Place,
        /// Its type.
        attr_type: StructId,
        /// The bool local that receives the result.
        result: LocalId,
    },
    /// A `RayQuery` operation: a method, or (`op: None`) allocating a query with the template
    /// flags in `args[0]`.
    RayQuery {
        /// The query (`None` when allocating).
        handle: Option<ExprId>,
        /// The method; `None` allocates.
        op: Option<dxr_abi::RayQueryOp>,
        /// 32-bit arguments in order.
        args: Vec<ExprId>,
        /// For TraceRayInline: the acceleration structure.
        accel: Option<GlobalId>,
        /// For TraceRayInline: the ray (a RayDesc place).
        ray: Option<Place>,
        /// Where the result goes.
        result: Option<LocalId>,
    },
    /// A wave or quad intrinsic (`WaveActiveSum(x)`, `QuadReadAcrossX(x)`, …): the lanes of
    /// the wave that reach it together exchange values; a statement because it synchronises.
    Wave {
        /// The intrinsic (of kind [`dxr_abi::IntrinsicKind::Wave`]).
        op: dxr_abi::Intrinsic,
        /// The value operand (a scalar or vector), when it takes one.
        value: Option<ExprId>,
        /// The lane index (`uint`) or lane mask (`uint4`), when it takes one.
        extra: Option<ExprId>,
        /// The local that receives the result.
        result: LocalId,
    },
    /// `CallShader(index, param)`.
    CallShader {
        /// ShaderIndex
        index: ExprId,
        /// The parameter struct place (inout).
        param: Place,
        /// Its type.
        param_type: StructId,
    },
    /// A `dx::HitObject` operation or `dx::MaybeReorderThread`.
    HitObject(Box<HitObjectCall>),
}

/// The `Interlocked*` operations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum AtomicOp {
    Add,
    Min,
    Max,
    And,
    Or,
    Xor,
    Exchange,
}

impl AtomicOp {
    /// The HLSL name without `Interlocked`.
    pub fn name(self) -> &'static str {
        match self {
            AtomicOp::Add => "Add",
            AtomicOp::Min => "Min",
            AtomicOp::Max => "Max",
            AtomicOp::And => "And",
            AtomicOp::Or => "Or",
            AtomicOp::Xor => "Xor",
            AtomicOp::Exchange => "Exchange",
        }
    }
}

/// A sequence of statements, each with its span.
pub type Block = Vec<(Stmt, Span)>;

/// A function.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Function {
    /// The name.
    pub name: String,
    /// Parameters.
    pub params: Vec<Param>,
    /// The return type.
    pub ret: Type,
    /// Locals, including sema's temporaries.
    pub locals: Vec<Local>,
    /// The expression arena.
    pub exprs: Vec<Expr>,
    /// The body.
    pub body: Block,
    /// Where it is defined.
    pub span: Span,
}

impl Function {
    /// The expression `id`.
    pub fn expr(&self, id: ExprId) -> &Expr {
        &self.exprs[id.0 as usize]
    }
}

/// An entry point.
#[derive(Clone, Debug, PartialEq)]
pub struct EntryPoint {
    /// The export name.
    pub name: String,
    /// The stage.
    pub stage: dxr_abi::Stage,
    /// The function.
    pub func: FuncId,
    /// `[numthreads(x, y, z)]` of a compute entry (`[1, 1, 1]` otherwise).
    pub numthreads: [u32; 3],
    /// `[WaveSize(N)]` or `[WaveSize(min, max[, preferred])]` of a compute entry: the wave
    /// sizes it accepts, `(min, max)`.
    pub wave_size: Option<(u32, u32)>,
    /// For a compute entry: the system value each parameter receives, in parameter order.
    pub compute_inputs: Vec<dxr_abi::ComputeInput>,
}

/// A constant buffer and its packed size.
#[derive(Clone, Debug, PartialEq)]
pub struct CBuffer {
    /// The name.
    pub name: String,
    /// Its binding slot.
    pub slot: u32,
    /// Size in bytes, rounded up to 16.
    pub size: u32,
    /// Its members, as globals.
    pub fields: Vec<GlobalId>,
}

/// A compiled translation unit.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Module {
    /// Struct definitions (built-ins such as `RayDesc` included).
    pub structs: Vec<StructDef>,
    /// Globals.
    pub globals: Vec<Global>,
    /// Constant buffers.
    pub cbuffers: Vec<CBuffer>,
    /// Functions.
    pub functions: Vec<Function>,
    /// Entry points.
    pub entries: Vec<EntryPoint>,
    /// Bytes of `static` globals per invocation.
    pub statics_size: u32,
    /// The function that initialises the `static` globals, run at the start of every entry.
    pub static_init: Option<FuncId>,
    /// Bytes of the constant block ([`GlobalKind::Constant`] globals).
    pub constants_size: u32,
    /// The function that computes the constant block, run once when the library is compiled
    /// (it reads nothing but literals and other constants).
    pub const_init: Option<FuncId>,
    /// The constant block's contents before `const_init` runs: the tables sema computed
    /// itself (initializer lists of constants), so a big table is data, not one statement per
    /// value. At most `constants_size` bytes; the rest starts zeroed.
    pub constant_image: Vec<u8>,
    /// String literals that code refers to by index (`printf` formats).
    pub strings: Vec<String>,
    /// Bytes of `groupshared` globals per thread group.
    pub groupshared_size: u32,
    /// Explicit `register(…)` assignments, by binding slot.
    pub registers: Vec<(u32, dxr_abi::Register)>,
    /// DXR state-object subobjects declared in the library, in source order.
    pub subobjects: Vec<dxr_abi::Subobject>,
    /// Struct fields (struct, field index) declared `row_major` (or under
    /// `#pragma pack_matrix(row_major)`): in buffer memory their matrices are stored row by row;
    /// other matrices there are stored column by column, DXC's default (a bare
    /// `StructuredBuffer<float4x4>` element always is, as in DXC).
    pub row_major_fields: std::collections::HashSet<(u32, u32)>,
}

impl Module {
    /// For each function (by index): whether it, or a function it calls, has a statement for
    /// which `pred` holds (`…WithGroupSync` barriers, wave intrinsics).
    pub fn functions_reaching(&self, pred: impl Fn(&Stmt) -> bool) -> Vec<bool> {
        self.functions_reaching_in(|_, s| pred(s))
    }

    /// [`Module::functions_reaching`] with the function the statement is in (for its locals'
    /// types).
    pub fn functions_reaching_in(&self, pred: impl Fn(&Function, &Stmt) -> bool) -> Vec<bool> {
        fn scan(
            f: &Function,
            b: &Block,
            pred: &dyn Fn(&Function, &Stmt) -> bool,
            calls: &mut Vec<u32>,
        ) -> bool {
            let mut hit = false;
            for (s, _) in b {
                hit |= pred(f, s);
                match s {
                    Stmt::If(_, a, b) | Stmt::Loop(a, b) => {
                        hit |= scan(f, a, pred, calls);
                        hit |= scan(f, b, pred, calls);
                    }
                    Stmt::Call(g, ..) => calls.push(g.0),
                    _ => {}
                }
            }
            hit
        }
        let mut calls = vec![Vec::new(); self.functions.len()];
        let mut reach: Vec<bool> = self
            .functions
            .iter()
            .zip(&mut calls)
            .map(|(f, c)| scan(f, &f.body, &pred, c))
            .collect();
        // Recursion is an error, but the fixpoint does not rely on its absence.
        let mut changed = true;
        while changed {
            changed = false;
            for f in 0..reach.len() {
                if !reach[f]
                    && calls[f]
                        .iter()
                        .any(|c| reach.get(*c as usize) == Some(&true))
                {
                    reach[f] = true;
                    changed = true;
                }
            }
        }
        reach
    }

    /// The struct `id`.
    pub fn struct_def(&self, id: StructId) -> &StructDef {
        &self.structs[id.0 as usize]
    }

    /// The global `id`.
    pub fn global(&self, id: GlobalId) -> &Global {
        &self.globals[id.0 as usize]
    }

    /// The function `id`.
    pub fn function(&self, id: FuncId) -> &Function {
        &self.functions[id.0 as usize]
    }

    /// The HLSL spelling of a type.
    pub fn type_name(&self, ty: &Type) -> String {
        match ty {
            Type::Void => "void".into(),
            Type::Scalar(k) => k.name().into(),
            Type::Vector(k, n) => format!("{}{n}", k.name()),
            Type::Matrix(k, r, c) => format!("{}{r}x{c}", k.name()),
            Type::RayQuery(f) => format!("RayQuery<0x{f:X}>"),
            Type::Struct(s) => self.struct_def(*s).name.clone(),
            Type::Array(t, n) => format!("{}[{n}]", self.type_name(t)),
            Type::Resource(ResourceType::AccelerationStructure) => {
                "RaytracingAccelerationStructure".into()
            }
            Type::Resource(ResourceType::RwTexture2D(k, n)) => {
                format!("RWTexture2D<{}>", self.type_name(&Type::vec(*k, *n)))
            }
            Type::Resource(ResourceType::Texture(shape, k, n, rw)) => format!(
                "{}{}<{}>",
                if *rw { "RW" } else { "" },
                shape.hlsl(),
                self.type_name(&Type::vec(*k, *n))
            ),
            Type::Resource(ResourceType::Texture2D(k, n)) => {
                format!("Texture2D<{}>", self.type_name(&Type::vec(*k, *n)))
            }
            Type::Resource(ResourceType::Sampler) => "SamplerState".into(),
            Type::Resource(ResourceType::Buffer {
                elem,
                stream: Stream::Append,
                ..
            }) => format!("AppendStructuredBuffer<{}>", self.type_name(elem)),
            Type::Resource(ResourceType::Buffer {
                elem,
                stream: Stream::Consume,
                ..
            }) => format!("ConsumeStructuredBuffer<{}>", self.type_name(elem)),
            Type::Resource(ResourceType::Buffer {
                elem,
                writable,
                structured,
                ..
            }) => format!(
                "{}{}<{}>",
                if *writable { "RW" } else { "" },
                if *structured {
                    "StructuredBuffer"
                } else {
                    "Buffer"
                },
                self.type_name(elem)
            ),
            Type::Resource(ResourceType::ByteAddress { writable }) => {
                format!("{}ByteAddressBuffer", if *writable { "RW" } else { "" })
            }
        }
    }

    /// Size in bytes of a type in memory, private or in a structured buffer (DXC's layout,
    /// C-like with natural alignment: a scalar, and a vector or matrix of it, aligns to the
    /// scalar's size, a struct to its most aligned field and its size rounds up to that; with
    /// only 32-bit members this is 4 bytes a scalar with no padding).
    pub fn size_of(&self, ty: &Type) -> u32 {
        match ty {
            Type::Void => 0,
            // A resource in memory is a descriptor slot + 1 (`ExprKind::ResourceSlot`).
            Type::Resource(_) => 4,
            Type::Scalar(k) => k.size(),
            Type::Vector(k, n) => k.size() * *n as u32,
            Type::Matrix(k, r, c) => k.size() * *r as u32 * *c as u32,
            Type::RayQuery(_) => 4,
            Type::Struct(s) => {
                let def = self.struct_def(*s);
                let end = match def.fields.last() {
                    Some((_, t)) => {
                        self.field_offset(*s, def.fields.len() as u32 - 1) + self.size_of(t)
                    }
                    None => 0,
                };
                end.next_multiple_of(self.align_of(ty))
            }
            Type::Array(t, n) => self.size_of(t) * n,
        }
    }

    /// Alignment in bytes of a type in memory (see [`Module::size_of`]).
    pub fn align_of(&self, ty: &Type) -> u32 {
        match ty {
            Type::Scalar(k) | Type::Vector(k, _) | Type::Matrix(k, _, _) => k.size(),
            Type::Array(t, _) => self.align_of(t),
            Type::Struct(s) => self
                .struct_def(*s)
                .fields
                .iter()
                .map(|(_, t)| self.align_of(t))
                .max()
                .unwrap_or(4)
                .max(4),
            _ => 4,
        }
    }

    /// Constant-buffer packing (FXC/DXC rules, fact sheet §9.1): the size of `ty` in a constant
    /// buffer and whether it must start a new 16-byte register, or `None` for types that cannot
    /// be constant-buffer members. Scalars and vectors never straddle a register; matrices take
    /// one register per column (`column_major`) or row, the last not padded; arrays start a
    /// register and give each element its own; structs start a register and pack their members
    /// by the same rules. A following member may share the last register of an array or struct.
    pub fn cbuffer_size(&self, ty: &Type, row_major: bool) -> Option<(u32, bool)> {
        match ty {
            Type::Scalar(k) => Some((k.size(), false)),
            Type::Vector(k, n) => Some((k.size() * *n as u32, false)),
            Type::Matrix(_, r, c) => {
                let (regs, len) = if row_major { (*r, *c) } else { (*c, *r) };
                Some(((regs as u32 - 1) * 16 + 4 * len as u32, true))
            }
            Type::Array(e, n) => {
                let (es, _) = self.cbuffer_size(e, row_major)?;
                Some(((n.max(&1) - 1) * es.div_ceil(16) * 16 + es, true))
            }
            Type::Struct(s) => {
                let offsets = self.cbuffer_field_offsets(*s, row_major)?;
                let def = self.struct_def(*s);
                let end = match (offsets.last(), def.fields.last()) {
                    (Some(o), Some((_, t))) => o + self.cbuffer_size(t, row_major)?.0,
                    _ => 0,
                };
                Some((end, true))
            }
            _ => None,
        }
    }

    /// Offsets of a struct's fields inside a constant buffer, relative to the struct's start.
    pub fn cbuffer_field_offsets(&self, id: StructId, row_major: bool) -> Option<Vec<u32>> {
        let mut offset: u32 = 0;
        let mut out = Vec::new();
        for (_, t) in &self.struct_def(id).fields {
            let (size, new_row) = self.cbuffer_size(t, row_major)?;
            offset = cbuffer_place(offset.next_multiple_of(cbuffer_align(t)), size, new_row);
            out.push(offset);
            offset += size;
        }
        Some(out)
    }

    /// Whether a type holds a 64-bit scalar anywhere (in a field, element or component).
    pub fn contains_64bit(&self, ty: &Type) -> bool {
        match ty {
            Type::Scalar(k) | Type::Vector(k, _) | Type::Matrix(k, _, _) => k.is_64bit(),
            Type::Array(t, _) => self.contains_64bit(t),
            Type::Struct(s) => self
                .struct_def(*s)
                .fields
                .iter()
                .any(|(_, t)| self.contains_64bit(t)),
            _ => false,
        }
    }

    /// Whether a type holds a matrix of a 64-bit kind anywhere.
    pub fn contains_64bit_matrix(&self, ty: &Type) -> bool {
        match ty {
            Type::Matrix(k, _, _) => k.is_64bit(),
            Type::Array(t, _) => self.contains_64bit_matrix(t),
            Type::Struct(s) => self
                .struct_def(*s)
                .fields
                .iter()
                .any(|(_, t)| self.contains_64bit_matrix(t)),
            _ => false,
        }
    }

    /// Byte offset of field `index` of struct `id` in memory (see [`Module::size_of`]).
    pub fn field_offset(&self, id: StructId, index: u32) -> u32 {
        let fields = &self.struct_def(id).fields;
        let mut offset: u32 = 0;
        for (i, (_, t)) in fields.iter().enumerate() {
            offset = offset.next_multiple_of(self.align_of(t));
            if i == index as usize {
                break;
            }
            offset += self.size_of(t);
        }
        offset
    }
}

/// The alignment of a constant-buffer member within its register: 8 bytes for 64-bit scalars
/// and vectors, else 4 (aggregates and matrices start a register anyway).
pub fn cbuffer_align(ty: &Type) -> u32 {
    match ty {
        Type::Scalar(k) | Type::Vector(k, _) => k.size(),
        _ => 4,
    }
}

/// Where a constant-buffer member of `size` bytes goes after `offset`: on a new 16-byte register
/// when it must start one or would straddle one.
pub fn cbuffer_place(offset: u32, size: u32, new_row: bool) -> u32 {
    let row_used = offset % 16;
    if new_row && row_used != 0 || row_used + size > 16 {
        offset.div_ceil(16) * 16
    } else {
        offset
    }
}

impl Module {
    /// A 32-bit id of a struct's layout (its name and field types, FNV-1a), compared at run time
    /// between a `TraceRay` caller's payload and the payload the called shaders declare.
    pub fn layout_id(&self, id: StructId) -> u32 {
        let mut h: u32 = 0x811c_9dc5;
        let mut eat = |s: &str| {
            for b in s.bytes() {
                h ^= b as u32;
                h = h.wrapping_mul(0x0100_0193);
            }
        };
        let def = self.struct_def(id);
        eat(&def.name);
        for (n, t) in &def.fields {
            eat(n);
            eat(&self.type_name(t));
        }
        h
    }
}
