//! `dx::HitObject` (shader execution reordering, DXR 1.2): its memory layout, which the
//! compiler's built-in struct and the runtime share, its methods and what each returns on a
//! miss and on a NOP object, and the operations that go through [`crate::HostFn::HitObject`].
//!
//! A hit object is a value in the invocation's private memory (HLSL gives it value semantics:
//! an assignment copies it). The runtime fills every field when it makes one, including the
//! values a getter returns on a miss or a NOP (zeros, identity matrices, the world ray as the
//! object ray), so every getter is a plain load in generated code.

use crate::ValueType;

/// What a hit object encodes ([`HitObjectData::kind`]).
pub mod hit_object_kind {
    /// Neither a hit nor a miss: `MakeNop`, a default-initialised object, or `FromRayQuery`
    /// on a query with nothing committed.
    pub const NOP: u32 = 0;
    /// A committed hit.
    pub const HIT: u32 = 1;
    /// A miss.
    pub const MISS: u32 = 2;
}

/// The layout of a `dx::HitObject`: 57 32-bit words, in the order of
/// [`HIT_OBJECT_FIELDS`]. All zero is a NOP object: the matrices are stored as their
/// difference from the identity, so a zeroed object (a declaration, an array or struct member)
/// reads identity matrices as a NOP must.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct HitObjectData {
    /// [`hit_object_kind`].
    pub kind: u32,
    /// The ray flags it was traced or made with (0 for a NOP).
    pub ray_flags: u32,
    /// World-space ray origin.
    pub origin: [f32; 3],
    /// `TMin`.
    pub tmin: f32,
    /// World-space direction.
    pub direction: [f32; 3],
    /// `RayTCurrent`: the hit's t, or `TMax` for a miss.
    pub t: f32,
    /// `InstanceIndex()` of the hit (0 otherwise).
    pub instance_index: u32,
    /// `InstanceID()` of the hit.
    pub instance_id: u32,
    /// `GeometryIndex()` of the hit.
    pub geometry_index: u32,
    /// `PrimitiveIndex()` of the hit.
    pub primitive_index: u32,
    /// `HitKind()` of the hit.
    pub hit_kind: u32,
    /// The hit group record (a hit) or miss record (a miss) `Invoke` runs.
    pub shader_table_index: u32,
    /// 1 when bound to a shader table record (0 for a NOP, and for an object from a RayQuery
    /// until `SetShaderTableIndex`).
    pub has_record: u32,
    /// Bytes of attributes committed (8 for triangles).
    pub attr_size: u32,
    /// Object-space origin (the world origin for a miss).
    pub object_origin: [f32; 3],
    /// Object-space direction (the world direction for a miss).
    pub object_direction: [f32; 3],
    /// Object-to-world minus the identity, 3×4 row by row (zero unless a hit).
    pub object_to_world: [f32; 12],
    /// World-to-object minus the identity, 3×4 row by row (zero unless a hit).
    pub world_to_object: [f32; 12],
    /// The committed attributes (at most 32 bytes).
    pub attrs: [u32; 8],
    /// The binding slot of the acceleration structure of the hit (`u32::MAX`: none), whose
    /// instances `Invoke`'s shaders see.
    pub accel: u32,
}

impl HitObjectData {
    /// The 3×4 identity, row by row.
    pub const IDENTITY: [f32; 12] = [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0];

    /// A 3×4 matrix as the object stores it (minus the identity).
    pub fn stored(m: [f32; 12]) -> [f32; 12] {
        std::array::from_fn(|i| m[i] - Self::IDENTITY[i])
    }
}

/// The shape of one [`HitObjectData`] field, for the compiler's built-in struct.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HitObjectField {
    /// `uint`
    Uint,
    /// `float`
    Float,
    /// `float3`
    Float3,
    /// `float3x4`, row by row
    Float3x4,
    /// `uint[8]`
    Words8,
}

/// The fields of [`HitObjectData`] in order: the built-in struct the compiler lays out the
/// same way (a test checks the sizes agree). The names are not HLSL-visible.
pub static HIT_OBJECT_FIELDS: &[(&str, HitObjectField)] = &[
    ("kind", HitObjectField::Uint),
    ("ray_flags", HitObjectField::Uint),
    ("origin", HitObjectField::Float3),
    ("tmin", HitObjectField::Float),
    ("direction", HitObjectField::Float3),
    ("t", HitObjectField::Float),
    ("instance_index", HitObjectField::Uint),
    ("instance_id", HitObjectField::Uint),
    ("geometry_index", HitObjectField::Uint),
    ("primitive_index", HitObjectField::Uint),
    ("hit_kind", HitObjectField::Uint),
    ("shader_table_index", HitObjectField::Uint),
    ("has_record", HitObjectField::Uint),
    ("attr_size", HitObjectField::Uint),
    ("object_origin", HitObjectField::Float3),
    ("object_direction", HitObjectField::Float3),
    ("object_to_world", HitObjectField::Float3x4),
    ("world_to_object", HitObjectField::Float3x4),
    ("attrs", HitObjectField::Words8),
    ("accel", HitObjectField::Uint),
];

/// Field indices in [`HIT_OBJECT_FIELDS`].
pub mod hit_object_field {
    /// `kind`
    pub const KIND: u32 = 0;
    /// `shader_table_index`
    pub const SHADER_TABLE_INDEX: u32 = 11;
}

/// A getter of `dx::HitObject`: a load of one field (and for `Is*` a comparison of the kind,
/// for the matrices the identity added back, and a transpose for the `4x3` ones).
#[derive(Clone, Copy, Debug)]
pub struct HitObjectGetter {
    /// The method name.
    pub name: &'static str,
    /// What it returns.
    pub returns: ValueType,
    /// The field it reads (an index into [`HIT_OBJECT_FIELDS`]).
    pub field: u32,
    /// What it returns on a miss.
    pub on_miss: &'static str,
    /// What it returns on a NOP object.
    pub on_nop: &'static str,
}

macro_rules! getters {
    ($($name:ident: $ret:ident, $field:literal, $miss:literal, $nop:literal;)*) => {
        /// Every getter of `dx::HitObject` (SM 6.9 HLSL spec, proposal 0027).
        pub static HIT_OBJECT_GETTERS: &[HitObjectGetter] = &[
            $(HitObjectGetter {
                name: stringify!($name),
                returns: ValueType::$ret,
                field: $field,
                on_miss: $miss,
                on_nop: $nop,
            },)*
        ];
    };
}

getters! {
    IsHit: Bool, 0, "false", "false";
    IsMiss: Bool, 0, "true", "false";
    IsNop: Bool, 0, "false", "true";
    GetRayFlags: Uint, 1, "its flags", "0";
    GetRayTMin: Float, 3, "its TMin", "0";
    GetRayTCurrent: Float, 5, "its TMax", "0";
    GetWorldRayOrigin: Float3, 2, "its origin", "0";
    GetWorldRayDirection: Float3, 4, "its direction", "0";
    GetInstanceIndex: Uint, 6, "0", "0";
    GetInstanceID: Uint, 7, "0", "0";
    GetGeometryIndex: Uint, 8, "0", "0";
    GetPrimitiveIndex: Uint, 9, "0", "0";
    GetHitKind: Uint, 10, "0", "0";
    GetShaderTableIndex: Uint, 11, "its miss index", "0";
    GetObjectRayOrigin: Float3, 14, "the world origin", "0";
    GetObjectRayDirection: Float3, 15, "the world direction", "0";
    GetObjectToWorld3x4: Float3x4, 16, "identity", "identity";
    GetObjectToWorld4x3: Float4x3, 16, "identity", "identity";
    GetWorldToObject3x4: Float3x4, 17, "identity", "identity";
    GetWorldToObject4x3: Float4x3, 17, "identity", "identity";
}

/// The operations of [`crate::HostFn::HitObject`]. Arguments are 32-bit words in a buffer:
/// an acceleration structure's binding slot first when the operation takes one, then its
/// scalar arguments, then a ray's 8 words (`RayDesc` order) when it takes one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u32)]
pub enum HitObjectOp {
    /// `HitObject::TraceRay`: `[accel, flags, mask, contribution, multiplier, miss, ray…]`;
    /// `data` is the payload.
    TraceRay = 0,
    /// `HitObject::FromRayQuery`: `[query, hit kind]`; `data` is the custom attributes (none:
    /// size 0).
    FromRayQuery = 1,
    /// `HitObject::MakeMiss`: `[flags, miss, ray…]`.
    MakeMiss = 2,
    /// `HitObject::Invoke`: `data` is the payload.
    Invoke = 3,
    /// `MaybeReorderThread`: `[with object (0/1), hint, hint bits]`.
    Reorder = 4,
    /// `SetShaderTableIndex`: `[index]`.
    SetShaderTableIndex = 5,
    /// `LoadLocalRootTableConstant`: `[byte offset]`; one word out.
    LoadLocalRootTableConstant = 6,
    /// `GetAttributes`: `data` receives the attributes.
    GetAttributes = 7,
}

impl HitObjectOp {
    /// The operation with code `op`.
    pub fn from_u32(op: u32) -> Option<HitObjectOp> {
        use HitObjectOp::*;
        [
            TraceRay,
            FromRayQuery,
            MakeMiss,
            Invoke,
            Reorder,
            SetShaderTableIndex,
            LoadLocalRootTableConstant,
            GetAttributes,
        ]
        .get(op as usize)
        .copied()
    }

    /// The intrinsic row whose stages it is checked against.
    pub fn intrinsic(self) -> crate::Intrinsic {
        use crate::Intrinsic as I;
        match self {
            HitObjectOp::TraceRay => I::HitObjectTraceRay,
            HitObjectOp::FromRayQuery => I::HitObjectFromRayQuery,
            HitObjectOp::MakeMiss => I::HitObjectMakeMiss,
            HitObjectOp::Invoke => I::HitObjectInvoke,
            HitObjectOp::Reorder => I::MaybeReorderThread,
            HitObjectOp::SetShaderTableIndex
            | HitObjectOp::LoadLocalRootTableConstant
            | HitObjectOp::GetAttributes => I::HitObject,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_field_table_matches_the_layout() {
        let words: usize = HIT_OBJECT_FIELDS
            .iter()
            .map(|(_, f)| match f {
                HitObjectField::Uint | HitObjectField::Float => 1,
                HitObjectField::Float3 => 3,
                HitObjectField::Float3x4 => 12,
                HitObjectField::Words8 => 8,
            })
            .sum();
        assert_eq!(words * 4, std::mem::size_of::<HitObjectData>());
        assert_eq!(
            HIT_OBJECT_FIELDS[hit_object_field::SHADER_TABLE_INDEX as usize].0,
            "shader_table_index"
        );
        let offset = |i: usize| -> usize {
            HIT_OBJECT_FIELDS[..i]
                .iter()
                .map(|(_, f)| match f {
                    HitObjectField::Uint | HitObjectField::Float => 4,
                    HitObjectField::Float3 => 12,
                    HitObjectField::Float3x4 => 48,
                    HitObjectField::Words8 => 32,
                })
                .sum()
        };
        assert_eq!(
            offset(11),
            std::mem::offset_of!(HitObjectData, shader_table_index)
        );
        assert_eq!(
            offset(16),
            std::mem::offset_of!(HitObjectData, object_to_world)
        );
        assert_eq!(offset(18), std::mem::offset_of!(HitObjectData, attrs));
        for g in HIT_OBJECT_GETTERS {
            assert!((g.field as usize) < HIT_OBJECT_FIELDS.len(), "{}", g.name);
        }
    }
}
