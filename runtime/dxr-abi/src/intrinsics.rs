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
}

impl Tier {
    /// "1.0" or "1.1".
    pub fn as_str(self) -> &'static str {
        match self {
            Tier::Dxr1_0 => "1.0",
            Tier::Dxr1_1 => "1.1",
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
        }
    }

    /// How many 32-bit words the value occupies.
    pub fn words(self) -> usize {
        match self {
            ValueType::Void => 0,
            ValueType::Bool | ValueType::Uint | ValueType::Float => 1,
            ValueType::Float2 => 2,
            ValueType::Uint3 | ValueType::Float3 => 3,
            ValueType::Float3x4 | ValueType::Float4x3 => 12,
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
}

use Stage::*;

const ALL: StageMask = StageMask::ALL;
const RT: StageMask = StageMask::RAY_TRACING;
const IS_AH_CH_MS: StageMask = StageMask::of(&[Intersection, AnyHit, ClosestHit, Miss]);
const IS_AH_CH: StageMask = StageMask::of(&[Intersection, AnyHit, ClosestHit]);

macro_rules! sv {
    ($name:literal, $ret:ident, $stages:expr, $tier:ident, $note:literal) => {
        IntrinsicInfo {
            name: $name,
            signature: concat!($name, "()"),
            returns: ValueType::$ret,
            stages: $stages,
            tier: Tier::$tier,
            kind: IntrinsicKind::SystemValue,
            note: $note,
        }
    };
}

/// A compute-only row: ray-tracing stages have no thread groups (fact sheet §2).
macro_rules! group_memory {
    ($name:literal, $sig:literal, $note:literal) => {
        IntrinsicInfo {
            name: $name,
            signature: $sig,
            returns: ValueType::Void,
            stages: StageMask::of(&[Compute]),
            tier: Tier::Dxr1_0,
            kind: IntrinsicKind::GroupMemory,
            note: $note,
        }
    };
}

/// Every DXR intrinsic with the stages that may call it.
///
/// The order is part of the ABI: a system value's index in this table is the id passed to
/// [`crate::HostFn::SysVal`].
pub static INTRINSICS: &[IntrinsicInfo] = &[
    sv!("DispatchRaysIndex", Uint3, RT, Dxr1_0, "index of the ray-generation thread"),
    sv!("DispatchRaysDimensions", Uint3, RT, Dxr1_0, "width, height, depth of the dispatch"),
    sv!("WorldRayOrigin", Float3, IS_AH_CH_MS, Dxr1_0, ""),
    sv!("WorldRayDirection", Float3, IS_AH_CH_MS, Dxr1_0, "not normalized"),
    sv!("RayTMin", Float, IS_AH_CH_MS, Dxr1_0, ""),
    sv!("RayTCurrent", Float, IS_AH_CH_MS, Dxr1_0, "see fact sheet §5.4"),
    sv!("RayFlags", Uint, IS_AH_CH_MS, Dxr1_0, "pipeline flags not included"),
    sv!("InstanceIndex", Uint, IS_AH_CH, Dxr1_0, ""),
    sv!("InstanceID", Uint, IS_AH_CH, Dxr1_0, "24-bit user value"),
    sv!("GeometryIndex", Uint, IS_AH_CH, Dxr1_1, ""),
    sv!("PrimitiveIndex", Uint, IS_AH_CH, Dxr1_0, ""),
    sv!("ObjectRayOrigin", Float3, IS_AH_CH, Dxr1_0, ""),
    sv!("ObjectRayDirection", Float3, IS_AH_CH, Dxr1_0, "not normalized"),
    sv!("ObjectToWorld3x4", Float3x4, IS_AH_CH, Dxr1_0, ""),
    sv!("ObjectToWorld4x3", Float4x3, IS_AH_CH, Dxr1_0, ""),
    sv!("WorldToObject3x4", Float3x4, IS_AH_CH, Dxr1_0, ""),
    sv!("WorldToObject4x3", Float4x3, IS_AH_CH, Dxr1_0, ""),
    sv!("ObjectToWorld", Float3x4, IS_AH_CH, Dxr1_0, "alias of ObjectToWorld3x4 (DXC, not in the spec)"),
    sv!("WorldToObject", Float3x4, IS_AH_CH, Dxr1_0, "alias of WorldToObject3x4 (DXC, not in the spec)"),
    sv!(
        "HitKind",
        Uint,
        StageMask::of(&[AnyHit, ClosestHit]),
        Dxr1_0,
        "[policy] not in intersection: DXC accepts it there, but its value is undefined"
    ),
    IntrinsicInfo {
        name: "TraceRay",
        signature: "void TraceRay(RaytracingAccelerationStructure, uint RayFlags, uint InstanceInclusionMask, uint RayContributionToHitGroupIndex, uint MultiplierForGeometryContributionToHitGroupIndex, uint MissShaderIndex, RayDesc Ray, inout payload_t Payload)",
        returns: ValueType::Void,
        stages: StageMask::of(&[RayGeneration, ClosestHit, Miss]),
        tier: Tier::Dxr1_0,
        kind: IntrinsicKind::Call,
        note: "recursion-limited",
    },
    IntrinsicInfo {
        name: "ReportHit",
        signature: "bool ReportHit(float THit, uint HitKind, attr_t Attributes)",
        returns: ValueType::Bool,
        stages: StageMask::of(&[Intersection]),
        tier: Tier::Dxr1_0,
        kind: IntrinsicKind::Call,
        note: "",
    },
    IntrinsicInfo {
        name: "IgnoreHit",
        signature: "void IgnoreHit()",
        returns: ValueType::Void,
        stages: StageMask::of(&[AnyHit]),
        tier: Tier::Dxr1_0,
        kind: IntrinsicKind::Call,
        note: "ends the any-hit shader",
    },
    IntrinsicInfo {
        name: "AcceptHitAndEndSearch",
        signature: "void AcceptHitAndEndSearch()",
        returns: ValueType::Void,
        stages: StageMask::of(&[AnyHit]),
        tier: Tier::Dxr1_0,
        kind: IntrinsicKind::Call,
        note: "ends the any-hit shader and any running intersection shader",
    },
    IntrinsicInfo {
        name: "CallShader",
        signature: "void CallShader(uint ShaderIndex, inout param_t Parameter)",
        returns: ValueType::Void,
        stages: StageMask::of(&[RayGeneration, ClosestHit, Miss, Callable]),
        tier: Tier::Dxr1_0,
        kind: IntrinsicKind::Call,
        note: "not bounded by the recursion limit",
    },
    IntrinsicInfo {
        name: "RayQuery",
        signature: "RayQuery<RAY_FLAGS> and its methods",
        returns: ValueType::Void,
        stages: ALL,
        tier: Tier::Dxr1_1,
        kind: IntrinsicKind::RayQuery,
        note: "any stage, compute too",
    },
    IntrinsicInfo {
        name: "printf",
        signature: "void printf(string format, ...)",
        returns: ValueType::Void,
        stages: ALL,
        tier: Tier::Dxr1_0,
        kind: IntrinsicKind::Call,
        note: "a line of the invocation's log (not in DXIL: DXC accepts it for SPIR-V only)",
    },
    group_memory!("groupshared", "groupshared T name", "a variable shared by a thread group; zeroed when the group starts"),
    group_memory!("GroupMemoryBarrier", "void GroupMemoryBarrier()", "orders groupshared accesses; does not wait"),
    group_memory!("GroupMemoryBarrierWithGroupSync", "void GroupMemoryBarrierWithGroupSync()", "waits for the whole group"),
    group_memory!("DeviceMemoryBarrier", "void DeviceMemoryBarrier()", "orders buffer and texture accesses; does not wait"),
    group_memory!("DeviceMemoryBarrierWithGroupSync", "void DeviceMemoryBarrierWithGroupSync()", "waits for the whole group"),
    group_memory!("AllMemoryBarrier", "void AllMemoryBarrier()", "orders all accesses; does not wait"),
    group_memory!("AllMemoryBarrierWithGroupSync", "void AllMemoryBarrierWithGroupSync()", "waits for the whole group"),
];

/// The index of `name` in [`INTRINSICS`].
pub fn intrinsic_index(name: &str) -> Option<u32> {
    INTRINSICS
        .iter()
        .position(|i| i.name == name)
        .map(|i| i as u32)
}

/// The row for `name`.
pub fn intrinsic(name: &str) -> Option<&'static IntrinsicInfo> {
    INTRINSICS.iter().find(|i| i.name == name)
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
    /// Every defined bit.
    pub const DEFINED: u32 = 0x3FF;

    /// Why a combination of flags is invalid (UB in DXR), or `None` when it is valid.
    pub fn invalid_combination(flags: u32) -> Option<&'static str> {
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

/// The `RayQuery` methods (fact sheet §8); a method's index is its op code in
/// [`crate::HostFn::RayQuery`]. Op `u32::MAX` allocates a new query.
pub static RAY_QUERY_METHODS: &[(&str, ValueType, RayQueryArgs)] = &[
    (
        "TraceRayInline",
        ValueType::Void,
        RayQueryArgs::TraceRayInline,
    ),
    ("Proceed", ValueType::Bool, RayQueryArgs::None),
    ("Abort", ValueType::Void, RayQueryArgs::None),
    (
        "CommitNonOpaqueTriangleHit",
        ValueType::Void,
        RayQueryArgs::None,
    ),
    (
        "CommitProceduralPrimitiveHit",
        ValueType::Void,
        RayQueryArgs::Float,
    ),
    ("CandidateType", ValueType::Uint, RayQueryArgs::None),
    ("CommittedStatus", ValueType::Uint, RayQueryArgs::None),
    ("RayFlags", ValueType::Uint, RayQueryArgs::None),
    ("WorldRayOrigin", ValueType::Float3, RayQueryArgs::None),
    ("WorldRayDirection", ValueType::Float3, RayQueryArgs::None),
    ("RayTMin", ValueType::Float, RayQueryArgs::None),
    (
        "CandidateTriangleRayT",
        ValueType::Float,
        RayQueryArgs::None,
    ),
    ("CommittedRayT", ValueType::Float, RayQueryArgs::None),
    (
        "CandidateProceduralPrimitiveNonOpaque",
        ValueType::Bool,
        RayQueryArgs::None,
    ),
    (
        "CandidateInstanceIndex",
        ValueType::Uint,
        RayQueryArgs::None,
    ),
    ("CandidateInstanceID", ValueType::Uint, RayQueryArgs::None),
    (
        "CandidateInstanceContributionToHitGroupIndex",
        ValueType::Uint,
        RayQueryArgs::None,
    ),
    (
        "CandidateGeometryIndex",
        ValueType::Uint,
        RayQueryArgs::None,
    ),
    (
        "CandidatePrimitiveIndex",
        ValueType::Uint,
        RayQueryArgs::None,
    ),
    (
        "CandidateObjectRayOrigin",
        ValueType::Float3,
        RayQueryArgs::None,
    ),
    (
        "CandidateObjectRayDirection",
        ValueType::Float3,
        RayQueryArgs::None,
    ),
    (
        "CandidateObjectToWorld3x4",
        ValueType::Float3x4,
        RayQueryArgs::None,
    ),
    (
        "CandidateObjectToWorld4x3",
        ValueType::Float4x3,
        RayQueryArgs::None,
    ),
    (
        "CandidateWorldToObject3x4",
        ValueType::Float3x4,
        RayQueryArgs::None,
    ),
    (
        "CandidateWorldToObject4x3",
        ValueType::Float4x3,
        RayQueryArgs::None,
    ),
    (
        "CandidateTriangleBarycentrics",
        ValueType::Float2,
        RayQueryArgs::None,
    ),
    (
        "CandidateTriangleFrontFace",
        ValueType::Bool,
        RayQueryArgs::None,
    ),
    (
        "CommittedInstanceIndex",
        ValueType::Uint,
        RayQueryArgs::None,
    ),
    ("CommittedInstanceID", ValueType::Uint, RayQueryArgs::None),
    (
        "CommittedInstanceContributionToHitGroupIndex",
        ValueType::Uint,
        RayQueryArgs::None,
    ),
    (
        "CommittedGeometryIndex",
        ValueType::Uint,
        RayQueryArgs::None,
    ),
    (
        "CommittedPrimitiveIndex",
        ValueType::Uint,
        RayQueryArgs::None,
    ),
    (
        "CommittedObjectRayOrigin",
        ValueType::Float3,
        RayQueryArgs::None,
    ),
    (
        "CommittedObjectRayDirection",
        ValueType::Float3,
        RayQueryArgs::None,
    ),
    (
        "CommittedObjectToWorld3x4",
        ValueType::Float3x4,
        RayQueryArgs::None,
    ),
    (
        "CommittedObjectToWorld4x3",
        ValueType::Float4x3,
        RayQueryArgs::None,
    ),
    (
        "CommittedWorldToObject3x4",
        ValueType::Float3x4,
        RayQueryArgs::None,
    ),
    (
        "CommittedWorldToObject4x3",
        ValueType::Float4x3,
        RayQueryArgs::None,
    ),
    (
        "CommittedTriangleBarycentrics",
        ValueType::Float2,
        RayQueryArgs::None,
    ),
    (
        "CommittedTriangleFrontFace",
        ValueType::Bool,
        RayQueryArgs::None,
    ),
];

/// The op code of a `RayQuery` method.
pub fn ray_query_method(name: &str) -> Option<u32> {
    RAY_QUERY_METHODS
        .iter()
        .position(|(n, _, _)| *n == name)
        .map(|i| i as u32)
}
