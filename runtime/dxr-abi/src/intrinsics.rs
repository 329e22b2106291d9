//! The one table of DXR intrinsics and system values (fact sheet §2).
//!
//! The compiler checks every call against [`INTRINSICS`] (the stage column), the runtime checks every
//! host call against it again, and `spec/stages.md` is generated from it.

use crate::{Stage, StageMask};

/// The DXR tier an intrinsic first appeared in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tier {
    /// DXR 1.0, shader model 6.3.
    Dxr1_0,
    /// DXR 1.1, shader model 6.5.
    Dxr1_1,
    /// DXR 1.2, shader model 6.9: shader execution reordering (`dx::HitObject`,
    /// `dx::MaybeReorderThread`) and opacity micromaps.
    Dxr1_2,
}

impl Tier {
    /// "1.0" or "1.1".
    pub fn as_str(self) -> &'static str {
        match self {
            Tier::Dxr1_0 => "1.0",
            Tier::Dxr1_1 => "1.1",
            Tier::Dxr1_2 => "1.2",
        }
    }

    /// The shader model that introduced the tier, as `(6, minor)`.
    pub fn shader_model(self) -> (u32, u32) {
        match self {
            Tier::Dxr1_0 => (6, 3),
            Tier::Dxr1_1 => (6, 5),
            Tier::Dxr1_2 => (6, 9),
        }
    }
}

/// The value an intrinsic produces, as laid out in the buffer a host call writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValueType {
    /// No value.
    Void,
    /// `bool`
    Bool,
    /// `uint`
    Uint,
    /// `float`
    Float,
    /// `uint3`
    Uint3,
    /// `float2`
    Float2,
    /// `float3`
    Float3,
    /// `float3x4` (row-major, 12 floats)
    Float3x4,
    /// `float4x3` (row-major, 12 floats)
    Float4x3,
    /// `uint4`
    Uint4,
    /// The operand's type `T` (wave and quad intrinsics are generic over it).
    Generic,
}

impl ValueType {
    /// The HLSL spelling.
    pub fn hlsl(self) -> &'static str {
        match self {
            ValueType::Void => "void",
            ValueType::Bool => "bool",
            ValueType::Uint => "uint",
            ValueType::Float => "float",
            ValueType::Uint3 => "uint3",
            ValueType::Float2 => "float2",
            ValueType::Float3 => "float3",
            ValueType::Float3x4 => "float3x4",
            ValueType::Float4x3 => "float4x3",
            ValueType::Uint4 => "uint4",
            ValueType::Generic => "T",
        }
    }

    /// How many 32-bit words the value occupies.
    pub fn words(self) -> usize {
        match self {
            ValueType::Void => 0,
            ValueType::Bool | ValueType::Uint | ValueType::Float => 1,
            ValueType::Float2 => 2,
            ValueType::Uint3 | ValueType::Float3 => 3,
            ValueType::Uint4 => 4,
            ValueType::Float3x4 | ValueType::Float4x3 => 12,
            // At most four 64-bit components.
            ValueType::Generic => 8,
        }
    }
}

/// How an intrinsic reaches the runtime.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IntrinsicKind {
    /// A system value read through [`crate::HostFn::SysVal`], identified by the table index.
    SystemValue,
    /// A call with its own host function (TraceRay, ReportHit, …).
    Call,
    /// Inline ray tracing (`RayQuery` objects and methods).
    RayQuery,
    /// Thread-group memory and barriers (compute shaders): `groupshared` variables and the
    /// barrier intrinsics, through [`crate::HostFn::Barrier`].
    GroupMemory,
    /// Wave and quad intrinsics: an operation over the active lanes of a wave, through
    /// [`crate::HostFn::Wave`]; [`IntrinsicInfo::wave`] says what it takes.
    Wave,
}

/// What the value operand of a wave or quad intrinsic may be (a scalar or a vector of up to
/// four components).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WaveOperand {
    /// No operand.
    None,
    /// A `bool` condition.
    Bool,
    /// Any scalar or vector, `bool` included.
    Any,
    /// A number (not `bool`).
    Numeric,
    /// An integer (`int`, `uint`, `int64_t`, `uint64_t`).
    Integer,
}

/// The second operand of a wave or quad intrinsic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WaveExtra {
    /// None.
    None,
    /// A lane index (`uint`): `WaveReadLaneAt`, `QuadReadLaneAt`.
    Lane,
    /// A `uint4` lane mask: the `WaveMultiPrefix*` partition.
    Mask,
}

/// One row of the intrinsic table.
#[derive(Clone, Copy, Debug)]
pub struct IntrinsicInfo {
    /// The HLSL name.
    pub name: &'static str,
    /// The HLSL signature, for documentation and diagnostics.
    pub signature: &'static str,
    /// What the call produces.
    pub returns: ValueType,
    /// Where it may be called.
    pub stages: StageMask,
    /// When it appeared.
    pub tier: Tier,
    /// How it is lowered.
    pub kind: IntrinsicKind,
    /// A note for the generated table (disagreements between sources, policies).
    pub note: &'static str,
    /// For wave and quad intrinsics: their operands.
    pub wave: Option<(WaveOperand, WaveExtra)>,
}

use Stage::*;

const ALL: StageMask = StageMask::ALL;
const RT: StageMask = StageMask::RAY_TRACING;
const IS_AH_CH_MS: StageMask = StageMask::of(&[Intersection, AnyHit, ClosestHit, Miss]);
const IS_AH_CH: StageMask = StageMask::of(&[Intersection, AnyHit, ClosestHit]);
/// Shader execution reordering: the stages that may call TraceRay.
const SER: StageMask = StageMask::of(&[RayGeneration, ClosestHit, Miss]);
/// Quads need lanes laid out as 2×2 pixels or compute threads (SM 6.6); ray-tracing stages
/// have no quads.
const QUAD: StageMask = StageMask::of(&[Compute]);

/// `stringify!` of a variant, or the HLSL spelling given for it.
macro_rules! name_or {
    ($v:ident) => {
        stringify!($v)
    };
    ($v:ident, $name:literal) => {
        $name
    };
}

/// One [`IntrinsicInfo`] row, by the kind of intrinsic.
macro_rules! row {
    (sv, ($($n:tt)*), $ret:ident, $stages:expr, $tier:ident, $note:literal) => {
        IntrinsicInfo {
            name: name_or!($($n)*),
            signature: concat!(name_or!($($n)*), "()"),
            returns: ValueType::$ret,
            stages: $stages,
            tier: Tier::$tier,
            kind: IntrinsicKind::SystemValue,
            note: $note,
            wave: None,
        }
    };
    (call, ($($n:tt)*), $sig:literal, $ret:ident, $stages:expr, $tier:ident, $note:literal) => {
        IntrinsicInfo {
            name: name_or!($($n)*),
            signature: $sig,
            returns: ValueType::$ret,
            stages: $stages,
            tier: Tier::$tier,
            kind: IntrinsicKind::Call,
            note: $note,
            wave: None,
        }
    };
    (ray_query, ($($n:tt)*), $sig:literal, $stages:expr, $note:literal) => {
        IntrinsicInfo {
            name: name_or!($($n)*),
            signature: $sig,
            returns: ValueType::Void,
            stages: $stages,
            tier: Tier::Dxr1_1,
            kind: IntrinsicKind::RayQuery,
            note: $note,
            wave: None,
        }
    };
    (wave, ($($n:tt)*), $sig:literal, $ret:ident, $stages:expr, $op:ident, $extra:ident, $note:literal) => {
        IntrinsicInfo {
            name: name_or!($($n)*),
            signature: $sig,
            returns: ValueType::$ret,
            stages: $stages,
            tier: Tier::Dxr1_0,
            kind: IntrinsicKind::Wave,
            note: $note,
            wave: Some((WaveOperand::$op, WaveExtra::$extra)),
        }
    };
    // A compute-only row: ray-tracing stages have no thread groups (fact sheet §2).
    (group_memory, ($($n:tt)*), $sig:literal, $note:literal) => {
        IntrinsicInfo {
            name: name_or!($($n)*),
            signature: $sig,
            returns: ValueType::Void,
            stages: StageMask::of(&[Compute]),
            tier: Tier::Dxr1_0,
            kind: IntrinsicKind::GroupMemory,
            note: $note,
            wave: None,
        }
    };
}

/// Generates [`Intrinsic`] and [`INTRINSICS`] from one list, so that an intrinsic is a variant
/// the compiler and runtime match exhaustively, never a name looked up at run time.
macro_rules! intrinsics {
    ($( $v:ident $(= $name:literal)? : $kind:ident ( $($arg:tt)* ) ),* $(,)?) => {
        /// A DXR intrinsic (a row of [`INTRINSICS`]); its discriminant is its row index, the id
        /// passed to [`crate::HostFn::SysVal`].
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        #[repr(u32)]
        pub enum Intrinsic {
            $(
                #[doc = concat!("`", name_or!($v $(, $name)?), "`")]
                $v,
            )*
        }

        impl Intrinsic {
            /// Every intrinsic, in table order.
            pub const ALL: &'static [Intrinsic] = &[$(Intrinsic::$v),*];
        }

        /// Every DXR intrinsic with the stages that may call it.
        ///
        /// The order is part of the ABI: a row's index is its [`Intrinsic`] discriminant.
        pub static INTRINSICS: &[IntrinsicInfo] = &[
            $( row!($kind, ($v $(, $name)?), $($arg)*) ),*
        ];
    };
}

intrinsics! {
    DispatchRaysIndex: sv(Uint3, RT, Dxr1_0, "index of the ray-generation thread"),
    DispatchRaysDimensions: sv(Uint3, RT, Dxr1_0, "width, height, depth of the dispatch"),
    WorldRayOrigin: sv(Float3, IS_AH_CH_MS, Dxr1_0, ""),
    WorldRayDirection: sv(Float3, IS_AH_CH_MS, Dxr1_0, "not normalized"),
    RayTMin: sv(Float, IS_AH_CH_MS, Dxr1_0, ""),
    RayTCurrent: sv(Float, IS_AH_CH_MS, Dxr1_0, "see fact sheet §5.4"),
    RayFlags: sv(Uint, IS_AH_CH_MS, Dxr1_0, "pipeline flags not included"),
    InstanceIndex: sv(Uint, IS_AH_CH, Dxr1_0, ""),
    InstanceID: sv(Uint, IS_AH_CH, Dxr1_0, "24-bit user value"),
    GeometryIndex: sv(Uint, IS_AH_CH, Dxr1_1, ""),
    PrimitiveIndex: sv(Uint, IS_AH_CH, Dxr1_0, ""),
    ObjectRayOrigin: sv(Float3, IS_AH_CH, Dxr1_0, ""),
    ObjectRayDirection: sv(Float3, IS_AH_CH, Dxr1_0, "not normalized"),
    ObjectToWorld3x4: sv(Float3x4, IS_AH_CH, Dxr1_0, ""),
    ObjectToWorld4x3: sv(Float4x3, IS_AH_CH, Dxr1_0, ""),
    WorldToObject3x4: sv(Float3x4, IS_AH_CH, Dxr1_0, ""),
    WorldToObject4x3: sv(Float4x3, IS_AH_CH, Dxr1_0, ""),
    ObjectToWorld: sv(Float3x4, IS_AH_CH, Dxr1_0, "alias of ObjectToWorld3x4 (DXC, not in the spec)"),
    WorldToObject: sv(Float3x4, IS_AH_CH, Dxr1_0, "alias of WorldToObject3x4 (DXC, not in the spec)"),
    HitKind: sv(
        Uint,
        StageMask::of(&[AnyHit, ClosestHit]),
        Dxr1_0,
        "[policy] not in intersection: DXC accepts it there, but its value is undefined"
    ),
    TraceRay: call(
        "void TraceRay(RaytracingAccelerationStructure, uint RayFlags, uint InstanceInclusionMask, uint RayContributionToHitGroupIndex, uint MultiplierForGeometryContributionToHitGroupIndex, uint MissShaderIndex, RayDesc Ray, inout payload_t Payload)",
        Void,
        StageMask::of(&[RayGeneration, ClosestHit, Miss]),
        Dxr1_0,
        "recursion-limited"
    ),
    ReportHit: call(
        "bool ReportHit(float THit, uint HitKind, attr_t Attributes)",
        Bool,
        StageMask::of(&[Intersection]),
        Dxr1_0,
        ""
    ),
    IgnoreHit: call("void IgnoreHit()", Void, StageMask::of(&[AnyHit]), Dxr1_0, "ends the any-hit shader"),
    AcceptHitAndEndSearch: call(
        "void AcceptHitAndEndSearch()",
        Void,
        StageMask::of(&[AnyHit]),
        Dxr1_0,
        "ends the any-hit shader and any running intersection shader"
    ),
    CallShader: call(
        "void CallShader(uint ShaderIndex, inout param_t Parameter)",
        Void,
        StageMask::of(&[RayGeneration, ClosestHit, Miss, Callable]),
        Dxr1_0,
        "not bounded by the recursion limit"
    ),
    RayQuery: ray_query("RayQuery<RAY_FLAGS> and its methods", ALL, "any stage, compute too"),
    HitObject = "dx::HitObject": call(
        "dx::HitObject h; h.IsHit(), h.GetRayTCurrent(), … (every getter, SetShaderTableIndex, GetAttributes)",
        Void,
        SER,
        Dxr1_2,
        "the type and its methods; a value (copies are independent), a NOP when declared; spec/pipeline.md lists each getter's value on a miss and a NOP"
    ),
    HitObjectTraceRay = "dx::HitObject::TraceRay": call(
        "dx::HitObject dx::HitObject::TraceRay(RaytracingAccelerationStructure, uint RayFlags, uint InstanceInclusionMask, uint RayContributionToHitGroupIndex, uint MultiplierForGeometryContributionToHitGroupIndex, uint MissShaderIndex, RayDesc Ray, inout payload_t Payload)",
        Void,
        SER,
        Dxr1_2,
        "traversal with any-hit and intersection shaders; no closest-hit or miss shader runs; recursion-limited"
    ),
    HitObjectInvoke = "dx::HitObject::Invoke": call(
        "void dx::HitObject::Invoke(dx::HitObject Hit, inout payload_t Payload)",
        Void,
        SER,
        Dxr1_2,
        "runs the object's closest-hit or miss shader; a NOP, or an object from a RayQuery with no shader table index, runs nothing; recursion-limited"
    ),
    HitObjectFromRayQuery = "dx::HitObject::FromRayQuery": call(
        "dx::HitObject dx::HitObject::FromRayQuery(RayQuery q [, uint CommittedCustomHitKind, attr_t CommittedCustomAttribs])",
        Void,
        SER,
        Dxr1_2,
        "the query's committed hit, bound to no shader table record; a NOP when nothing is committed"
    ),
    HitObjectMakeMiss = "dx::HitObject::MakeMiss": call(
        "dx::HitObject dx::HitObject::MakeMiss(uint RayFlags, uint MissShaderIndex, RayDesc Ray)",
        Void,
        SER,
        Dxr1_2,
        "a miss without tracing"
    ),
    HitObjectMakeNop = "dx::HitObject::MakeNop": call(
        "dx::HitObject dx::HitObject::MakeNop()",
        Void,
        SER,
        Dxr1_2,
        "neither hit nor miss"
    ),
    MaybeReorderThread = "dx::MaybeReorderThread": call(
        "void dx::MaybeReorderThread(dx::HitObject Hit [, uint CoherenceHint, uint NumCoherenceHintBitsFromLSB]) or (uint CoherenceHint, uint NumCoherenceHintBitsFromLSB)",
        Void,
        StageMask::of(&[RayGeneration]),
        Dxr1_2,
        "a real reorder point: the threads of a tile that reach it continue sorted by hit/miss/NOP, shader table index and hint (spec/pipeline.md)"
    ),
    Printf = "printf": call(
        "void printf(string format, ...)",
        Void,
        ALL,
        Dxr1_0,
        "a line of the invocation's log (not in DXIL: DXC accepts it for SPIR-V only)"
    ),
    Groupshared = "groupshared": group_memory(
        "groupshared T name",
        "a variable shared by a thread group; zeroed when the group starts"
    ),
    GroupMemoryBarrier: group_memory("void GroupMemoryBarrier()", "orders groupshared accesses; does not wait"),
    GroupMemoryBarrierWithGroupSync: group_memory("void GroupMemoryBarrierWithGroupSync()", "waits for the whole group"),
    DeviceMemoryBarrier: group_memory("void DeviceMemoryBarrier()", "orders buffer and texture accesses; does not wait"),
    DeviceMemoryBarrierWithGroupSync: group_memory("void DeviceMemoryBarrierWithGroupSync()", "waits for the whole group"),
    AllMemoryBarrier: group_memory("void AllMemoryBarrier()", "orders all accesses; does not wait"),
    AllMemoryBarrierWithGroupSync: group_memory("void AllMemoryBarrierWithGroupSync()", "waits for the whole group"),
    WaveGetLaneCount: wave("uint WaveGetLaneCount()", Uint, ALL, None, None, "lanes per wave: --wave-size (default 32)"),
    WaveGetLaneIndex: wave("uint WaveGetLaneIndex()", Uint, ALL, None, None, "[policy] 0 outside ray generation and compute: there each invocation is a wave of its own"),
    WaveIsFirstLane: wave("bool WaveIsFirstLane()", Bool, ALL, None, None, ""),
    WaveActiveAnyTrue: wave("bool WaveActiveAnyTrue(bool)", Bool, ALL, Bool, None, ""),
    WaveActiveAllTrue: wave("bool WaveActiveAllTrue(bool)", Bool, ALL, Bool, None, ""),
    WaveActiveBallot: wave("uint4 WaveActiveBallot(bool)", Uint4, ALL, Bool, None, ""),
    WaveReadLaneFirst: wave("T WaveReadLaneFirst(T)", Generic, ALL, Any, None, ""),
    WaveReadLaneAt: wave("T WaveReadLaneAt(T, uint lane)", Generic, ALL, Any, Lane, "an inactive lane is a run-time error (undefined in D3D)"),
    WaveActiveAllEqual: wave("bool WaveActiveAllEqual(T)", Bool, ALL, Any, None, "boolN for a vector"),
    WaveActiveCountBits: wave("uint WaveActiveCountBits(bool)", Uint, ALL, Bool, None, ""),
    WaveActiveSum: wave("T WaveActiveSum(T)", Generic, ALL, Numeric, None, "summed in lane order"),
    WaveActiveProduct: wave("T WaveActiveProduct(T)", Generic, ALL, Numeric, None, "multiplied in lane order"),
    WaveActiveMin: wave("T WaveActiveMin(T)", Generic, ALL, Numeric, None, ""),
    WaveActiveMax: wave("T WaveActiveMax(T)", Generic, ALL, Numeric, None, ""),
    WaveActiveBitAnd: wave("T WaveActiveBitAnd(T)", Generic, ALL, Integer, None, ""),
    WaveActiveBitOr: wave("T WaveActiveBitOr(T)", Generic, ALL, Integer, None, ""),
    WaveActiveBitXor: wave("T WaveActiveBitXor(T)", Generic, ALL, Integer, None, ""),
    WavePrefixCountBits: wave("uint WavePrefixCountBits(bool)", Uint, ALL, Bool, None, "lanes below this one"),
    WavePrefixSum: wave("T WavePrefixSum(T)", Generic, ALL, Numeric, None, "exclusive: lanes below this one"),
    WavePrefixProduct: wave("T WavePrefixProduct(T)", Generic, ALL, Numeric, None, "exclusive: lanes below this one"),
    WaveMatch: wave("uint4 WaveMatch(T)", Uint4, ALL, Any, None, "SM 6.5"),
    WaveMultiPrefixSum: wave("T WaveMultiPrefixSum(T, uint4 mask)", Generic, ALL, Numeric, Mask, "SM 6.5"),
    WaveMultiPrefixProduct: wave("T WaveMultiPrefixProduct(T, uint4 mask)", Generic, ALL, Numeric, Mask, "SM 6.5"),
    WaveMultiPrefixCountBits: wave("uint WaveMultiPrefixCountBits(bool, uint4 mask)", Uint, ALL, Bool, Mask, "SM 6.5"),
    WaveMultiPrefixBitAnd: wave("T WaveMultiPrefixBitAnd(T, uint4 mask)", Generic, ALL, Integer, Mask, "SM 6.5"),
    WaveMultiPrefixBitOr: wave("T WaveMultiPrefixBitOr(T, uint4 mask)", Generic, ALL, Integer, Mask, "SM 6.5"),
    WaveMultiPrefixBitXor: wave("T WaveMultiPrefixBitXor(T, uint4 mask)", Generic, ALL, Integer, Mask, "SM 6.5"),
    QuadReadAcrossX: wave("T QuadReadAcrossX(T)", Generic, QUAD, Any, None, "SM 6.6 compute: quads are lanes 4k..4k+3"),
    QuadReadAcrossY: wave("T QuadReadAcrossY(T)", Generic, QUAD, Any, None, "SM 6.6 compute"),
    QuadReadAcrossDiagonal: wave("T QuadReadAcrossDiagonal(T)", Generic, QUAD, Any, None, "SM 6.6 compute"),
    QuadReadLaneAt: wave("T QuadReadLaneAt(T, uint quadLane)", Generic, QUAD, Any, Lane, "SM 6.6 compute"),
    QuadAny: wave("bool QuadAny(bool)", Bool, QUAD, Bool, None, "SM 6.7"),
    QuadAll: wave("bool QuadAll(bool)", Bool, QUAD, Bool, None, "SM 6.7"),
}

impl Intrinsic {
    /// Its row of [`INTRINSICS`].
    pub fn info(self) -> &'static IntrinsicInfo {
        &INTRINSICS[self as usize]
    }

    /// The HLSL name.
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// The intrinsic HLSL calls `name` (exact, as HLSL is case-sensitive).
    pub fn from_name(name: &str) -> Option<Intrinsic> {
        Intrinsic::ALL.iter().copied().find(|i| i.name() == name)
    }

    /// The intrinsic with row index `index` (the id JIT code passes to the host).
    pub fn from_u32(index: u32) -> Option<Intrinsic> {
        Intrinsic::ALL.get(index as usize).copied()
    }

    /// Whether a wave intrinsic needs its thread to run as a lane of a wave (every one but
    /// `WaveGetLaneCount`, whose value is the dispatch's).
    pub fn needs_lanes(self) -> bool {
        self.info().kind == IntrinsicKind::Wave && self != Intrinsic::WaveGetLaneCount
    }

    /// For a barrier: `(waits for the group, orders device memory)`.
    pub fn barrier_mode(self) -> Option<(bool, bool)> {
        use Intrinsic as I;
        match self {
            I::GroupMemoryBarrier => Some((false, false)),
            I::GroupMemoryBarrierWithGroupSync => Some((true, false)),
            I::DeviceMemoryBarrier | I::AllMemoryBarrier => Some((false, true)),
            I::DeviceMemoryBarrierWithGroupSync | I::AllMemoryBarrierWithGroupSync => {
                Some((true, true))
            }
            _ => None,
        }
    }
}

/// Named constants HLSL predefines for ray tracing (fact sheet §3).
pub static CONSTANTS: &[(&str, u32)] = &[
    ("RAY_FLAG_NONE", 0x000),
    ("RAY_FLAG_FORCE_OPAQUE", 0x001),
    ("RAY_FLAG_FORCE_NON_OPAQUE", 0x002),
    ("RAY_FLAG_ACCEPT_FIRST_HIT_AND_END_SEARCH", 0x004),
    ("RAY_FLAG_SKIP_CLOSEST_HIT_SHADER", 0x008),
    ("RAY_FLAG_CULL_BACK_FACING_TRIANGLES", 0x010),
    ("RAY_FLAG_CULL_FRONT_FACING_TRIANGLES", 0x020),
    ("RAY_FLAG_CULL_OPAQUE", 0x040),
    ("RAY_FLAG_CULL_NON_OPAQUE", 0x080),
    ("RAY_FLAG_SKIP_TRIANGLES", 0x100),
    ("RAY_FLAG_SKIP_PROCEDURAL_PRIMITIVES", 0x200),
    ("RAY_FLAG_FORCE_OMM_2_STATE", 0x400),
    ("RAYQUERY_FLAG_NONE", 0x0),
    ("RAYQUERY_FLAG_ALLOW_OPACITY_MICROMAPS", 0x1),
    ("RAYQUERY_FLAG_ALLOW_CLUSTERED_GEOMETRY", 0x2),
    ("RAYTRACING_PIPELINE_FLAG_NONE", 0x0),
    ("RAYTRACING_PIPELINE_FLAG_SKIP_TRIANGLES", 0x100),
    ("RAYTRACING_PIPELINE_FLAG_SKIP_PROCEDURAL_PRIMITIVES", 0x200),
    ("RAYTRACING_PIPELINE_FLAG_ALLOW_OPACITY_MICROMAPS", 0x400),
    ("HIT_KIND_NONE", 0),
    ("HIT_KIND_TRIANGLE_FRONT_FACE", 254),
    ("HIT_KIND_TRIANGLE_BACK_FACE", 255),
    ("COMMITTED_NOTHING", 0),
    ("COMMITTED_TRIANGLE_HIT", 1),
    ("COMMITTED_PROCEDURAL_PRIMITIVE_HIT", 2),
    ("CANDIDATE_NON_OPAQUE_TRIANGLE", 0),
    ("CANDIDATE_PROCEDURAL_PRIMITIVE", 1),
];

/// Ray flag bits (fact sheet §3.1).
pub mod ray_flags {
    /// Every candidate is opaque.
    pub const FORCE_OPAQUE: u32 = 0x001;
    /// Every candidate is non-opaque.
    pub const FORCE_NON_OPAQUE: u32 = 0x002;
    /// The first accepted hit ends the search.
    pub const ACCEPT_FIRST_HIT_AND_END_SEARCH: u32 = 0x004;
    /// Do not run the closest-hit shader.
    pub const SKIP_CLOSEST_HIT_SHADER: u32 = 0x008;
    /// Cull back-facing triangles.
    pub const CULL_BACK_FACING_TRIANGLES: u32 = 0x010;
    /// Cull front-facing triangles.
    pub const CULL_FRONT_FACING_TRIANGLES: u32 = 0x020;
    /// Cull opaque primitives.
    pub const CULL_OPAQUE: u32 = 0x040;
    /// Cull non-opaque primitives.
    pub const CULL_NON_OPAQUE: u32 = 0x080;
    /// Cull all triangles.
    pub const SKIP_TRIANGLES: u32 = 0x100;
    /// Cull all procedural primitives.
    pub const SKIP_PROCEDURAL_PRIMITIVES: u32 = 0x200;
    /// Read 4-state opacity micromaps as 2-state (SM 6.9).
    pub const FORCE_OMM_2_STATE: u32 = 0x400;
    /// Every defined bit.
    pub const DEFINED: u32 = 0x7FF;

    /// Why a combination of flags is invalid (UB in DXR), or `None` when it is valid.
    #[inline]
    pub fn invalid_combination(flags: u32) -> Option<&'static str> {
        // One defined flag or none (most rays, checked per ray) cannot be a bad combination.
        if flags & flags.wrapping_sub(1) == 0 && flags & !DEFINED == 0 {
            return None;
        }
        let opacity = [FORCE_OPAQUE, FORCE_NON_OPAQUE, CULL_OPAQUE, CULL_NON_OPAQUE];
        if flags & !DEFINED != 0 {
            return Some("undefined ray flag bits are set");
        }
        if opacity.iter().filter(|f| flags & **f != 0).count() > 1 {
            return Some("at most one of FORCE_OPAQUE, FORCE_NON_OPAQUE, CULL_OPAQUE and CULL_NON_OPAQUE may be set");
        }
        if flags & CULL_BACK_FACING_TRIANGLES != 0 && flags & CULL_FRONT_FACING_TRIANGLES != 0 {
            return Some(
                "CULL_BACK_FACING_TRIANGLES and CULL_FRONT_FACING_TRIANGLES exclude each other",
            );
        }
        if flags & SKIP_TRIANGLES != 0
            && flags
                & (CULL_BACK_FACING_TRIANGLES
                    | CULL_FRONT_FACING_TRIANGLES
                    | SKIP_PROCEDURAL_PRIMITIVES)
                != 0
        {
            return Some(
                "SKIP_TRIANGLES excludes the face-culling flags and SKIP_PROCEDURAL_PRIMITIVES",
            );
        }
        None
    }
}

/// Render the intrinsic × stage table as Markdown (the body of `spec/stages.md`).
pub fn stage_table_markdown() -> String {
    let mut s = String::new();
    s.push_str("# Intrinsic availability per stage\n\n");
    s.push_str("<!-- Generated from runtime/dxr-abi/src/intrinsics.rs by `cargo run -p dxr-run -- stage-table > spec/stages.md`. Do not edit; a test fails when it is stale. -->\n\n");
    s.push_str("`Y` = allowed. The compiler checks this table over each entry point's call graph; the runtime checks it again on every host call.\n\n");
    s.push_str("| intrinsic | returns | tier |");
    for st in Stage::ALL {
        s.push_str(&format!(" {} |", st.abbreviation()));
    }
    s.push_str(" note |\n|---|---|---|");
    for _ in Stage::ALL {
        s.push_str(":-:|");
    }
    s.push_str("---|\n");
    for i in INTRINSICS {
        s.push_str(&format!(
            "| `{}` | `{}` | {} |",
            i.name,
            i.returns.hlsl(),
            i.tier.as_str()
        ));
        for st in Stage::ALL {
            s.push_str(if i.stages.contains(st) { " Y |" } else { " |" });
        }
        s.push_str(&format!(" {} |\n", i.note));
    }
    s.push_str("\n## `dx::HitObject` getters\n\n");
    s.push_str("Loads of the object's fields (`HitObjectData`), in the stages of the `dx::HitObject` row; what each returns on a miss and on a NOP object.\n\n");
    s.push_str("| getter | returns | on a miss | on a NOP |\n|---|---|---|---|\n");
    for g in crate::HIT_OBJECT_GETTERS {
        s.push_str(&format!(
            "| {} | {} | {} | {} |\n",
            g.name,
            g.returns.hlsl(),
            g.on_miss,
            g.on_nop
        ));
    }
    s
}

/// What a `RayQuery` method takes after the query itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RayQueryArgs {
    /// Nothing.
    None,
    /// `(RaytracingAccelerationStructure, uint RayFlags, uint InstanceInclusionMask, RayDesc)`
    TraceRayInline,
    /// `(float t)`
    Float,
}

/// Generates [`RayQueryOp`] and its table from one list.
macro_rules! ray_query_ops {
    ($( $v:ident: $ret:ident, $args:ident; )*) => {
        /// A `RayQuery` method (fact sheet §8); its discriminant is its op code in
        /// [`crate::HostFn::RayQuery`]. Op `u32::MAX` allocates a new query.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[repr(u32)]
        pub enum RayQueryOp {
            $(
                #[doc = concat!("`", stringify!($v), "`")]
                $v,
            )*
        }

        impl RayQueryOp {
            /// Every method, in op-code order.
            pub const ALL: &'static [RayQueryOp] = &[$(RayQueryOp::$v),*];

            /// The method's HLSL name.
            pub fn name(self) -> &'static str {
                match self {
                    $(RayQueryOp::$v => stringify!($v),)*
                }
            }

            /// What it returns.
            pub fn returns(self) -> ValueType {
                match self {
                    $(RayQueryOp::$v => ValueType::$ret,)*
                }
            }

            /// What it takes.
            pub fn args(self) -> RayQueryArgs {
                match self {
                    $(RayQueryOp::$v => RayQueryArgs::$args,)*
                }
            }
        }
    };
}

ray_query_ops! {
    TraceRayInline: Void, TraceRayInline;
    Proceed: Bool, None;
    Abort: Void, None;
    CommitNonOpaqueTriangleHit: Void, None;
    CommitProceduralPrimitiveHit: Void, Float;
    CandidateType: Uint, None;
    CommittedStatus: Uint, None;
    RayFlags: Uint, None;
    WorldRayOrigin: Float3, None;
    WorldRayDirection: Float3, None;
    RayTMin: Float, None;
    CandidateTriangleRayT: Float, None;
    CommittedRayT: Float, None;
    CandidateProceduralPrimitiveNonOpaque: Bool, None;
    CandidateInstanceIndex: Uint, None;
    CandidateInstanceID: Uint, None;
    CandidateInstanceContributionToHitGroupIndex: Uint, None;
    CandidateGeometryIndex: Uint, None;
    CandidatePrimitiveIndex: Uint, None;
    CandidateObjectRayOrigin: Float3, None;
    CandidateObjectRayDirection: Float3, None;
    CandidateObjectToWorld3x4: Float3x4, None;
    CandidateObjectToWorld4x3: Float4x3, None;
    CandidateWorldToObject3x4: Float3x4, None;
    CandidateWorldToObject4x3: Float4x3, None;
    CandidateTriangleBarycentrics: Float2, None;
    CandidateTriangleFrontFace: Bool, None;
    CommittedInstanceIndex: Uint, None;
    CommittedInstanceID: Uint, None;
    CommittedInstanceContributionToHitGroupIndex: Uint, None;
    CommittedGeometryIndex: Uint, None;
    CommittedPrimitiveIndex: Uint, None;
    CommittedObjectRayOrigin: Float3, None;
    CommittedObjectRayDirection: Float3, None;
    CommittedObjectToWorld3x4: Float3x4, None;
    CommittedObjectToWorld4x3: Float4x3, None;
    CommittedWorldToObject3x4: Float3x4, None;
    CommittedWorldToObject4x3: Float4x3, None;
    CommittedTriangleBarycentrics: Float2, None;
    CommittedTriangleFrontFace: Bool, None;
}

impl RayQueryOp {
    /// The method HLSL calls `name`.
    pub fn from_name(name: &str) -> Option<RayQueryOp> {
        RayQueryOp::ALL.iter().copied().find(|o| o.name() == name)
    }

    /// The method with op code `op`.
    pub fn from_u32(op: u32) -> Option<RayQueryOp> {
        RayQueryOp::ALL.get(op as usize).copied()
    }
}
