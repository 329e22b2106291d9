//! `#[repr(C)]` layouts shared by JIT code and the runtime, and the host function table.
//!
//! JIT code receives one [`InvocationCtx`] pointer per shader invocation. It reads resource
//! descriptors through `ctx.resources` and calls the runtime through `ctx.host`, a table of function
//! pointers indexed by [`HostFn`]; no absolute address is ever baked into generated code. Payload
//! and attributes travel by pointer so that a later SIMD or ray-stream mode can keep this ABI.

use crate::{Intrinsic, Stage, StageMask};
use std::ffi::c_void;
use std::mem::offset_of;

/// `RayDesc` as HLSL lays it out: two float4 slots, 32 bytes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct RayDesc {
    /// `float3 Origin`
    pub origin: [f32; 3],
    /// `float TMin`
    pub tmin: f32,
    /// `float3 Direction`
    pub direction: [f32; 3],
    /// `float TMax`
    pub tmax: f32,
}

/// The arguments of one `TraceRay` call, written by JIT code into a stack slot.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C)]
pub struct TraceRayArgs {
    /// Binding slot of the acceleration structure.
    pub accel_slot: u32,
    /// `RayFlags`
    pub ray_flags: u32,
    /// `InstanceInclusionMask`
    pub instance_mask: u32,
    /// `RayContributionToHitGroupIndex`
    pub ray_contribution: u32,
    /// `MultiplierForGeometryContributionToHitGroupIndex`
    pub geometry_multiplier: u32,
    /// `MissShaderIndex`
    pub miss_index: u32,
    /// Size in bytes of the payload struct the caller passes.
    pub payload_size: u32,
    /// Id of the payload type (a hash of its layout), checked against the callee's.
    pub payload_type: u32,
    /// The ray.
    pub ray: RayDesc,
}

/// What kind of resource a [`ResourceDesc`] describes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum ResourceKind {
    /// Constant buffer bytes (`cbuffer`, `ConstantBuffer<T>`, `$Globals`).
    ConstantBuffer = 0,
    /// `RaytracingAccelerationStructure`; `data` points at a runtime-owned object.
    AccelerationStructure = 1,
    /// `RWTexture2D<T>`: `width × height` texels of `stride` bytes, rows tightly packed.
    RwTexture2D = 2,
    /// `Texture2D<T>`: as `RwTexture2D`, read-only; texels are 32-bit components.
    Texture2D = 3,
    /// `SamplerState`: `width` = filter (0 point, 1 linear), `height` = address mode for u,
    /// `depth` = address mode for v (0 wrap, 1 clamp, 2 mirror, 3 border with 0).
    Sampler = 4,
    /// A buffer: `width` elements of `stride` bytes (`len` bytes in all).
    Buffer = 5,
}

/// One bound resource as JIT code sees it. The runtime keeps an array of these per dispatch, in
/// the binding-slot order that the compiler's [`crate::Reflection`] assigned.
#[derive(Clone, Copy, Debug)]
#[repr(C)]
pub struct ResourceDesc {
    /// Start of the resource's memory.
    pub data: *mut u8,
    /// Size of that memory in bytes.
    pub len: u64,
    /// Width in elements (textures) or element count (buffers).
    pub width: u32,
    /// Height in texels (2D textures), else 1.
    pub height: u32,
    /// Depth (3D textures, arrays), else 1.
    pub depth: u32,
    /// Bytes per element.
    pub stride: u32,
    /// A [`ResourceKind`] as `u32`.
    pub kind: u32,
    /// Padding to 40 bytes.
    pub _pad: u32,
}

impl ResourceDesc {
    /// No resource: what an unbound slot or an out-of-range array index reads (zeros).
    pub const NULL: ResourceDesc = ResourceDesc {
        data: std::ptr::null_mut(),
        len: 0,
        width: 0,
        height: 0,
        depth: 0,
        stride: 0,
        kind: 0,
        _pad: 0,
    };
}

/// Byte offsets of [`ResourceDesc`] fields that generated code reads.
pub mod resource_desc_offsets {
    use super::*;
    /// `data`
    pub const DATA: i32 = offset_of!(ResourceDesc, data) as i32;
    /// `len`
    pub const LEN: i32 = offset_of!(ResourceDesc, len) as i32;
    /// `width`
    pub const WIDTH: i32 = offset_of!(ResourceDesc, width) as i32;
    /// `stride`
    pub const STRIDE: i32 = offset_of!(ResourceDesc, stride) as i32;
    /// `height`
    pub const HEIGHT: i32 = offset_of!(ResourceDesc, height) as i32;
    /// `depth`
    pub const DEPTH: i32 = offset_of!(ResourceDesc, depth) as i32;
    /// Size of one descriptor.
    pub const SIZE: i32 = std::mem::size_of::<ResourceDesc>() as i32;
}

/// A compute thread's system values, passed in the entry's payload pointer; each entry
/// parameter with one of the semantics points at its field.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[repr(C)]
pub struct ComputeIds {
    /// `SV_DispatchThreadID` = group × numthreads + group thread
    pub dispatch_thread_id: [u32; 3],
    /// `SV_GroupID`
    pub group_id: [u32; 3],
    /// `SV_GroupThreadID`
    pub group_thread_id: [u32; 3],
    /// `SV_GroupIndex` = z·X·Y + y·X + x of the group thread
    pub group_index: u32,
}

/// The system-value semantics a compute entry parameter may carry.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ComputeInput {
    /// `SV_DispatchThreadID` (uint, uint2 or uint3)
    DispatchThreadId,
    /// `SV_GroupID` (uint, uint2 or uint3)
    GroupId,
    /// `SV_GroupThreadID` (uint, uint2 or uint3)
    GroupThreadId,
    /// `SV_GroupIndex` (uint)
    GroupIndex,
}

impl ComputeInput {
    /// Every compute input.
    pub const ALL: [ComputeInput; 4] = [
        ComputeInput::DispatchThreadId,
        ComputeInput::GroupId,
        ComputeInput::GroupThreadId,
        ComputeInput::GroupIndex,
    ];

    /// The semantic as written in HLSL (matched case-insensitively, as DXC does).
    pub fn semantic(self) -> &'static str {
        match self {
            ComputeInput::DispatchThreadId => "SV_DispatchThreadID",
            ComputeInput::GroupId => "SV_GroupID",
            ComputeInput::GroupThreadId => "SV_GroupThreadID",
            ComputeInput::GroupIndex => "SV_GroupIndex",
        }
    }

    /// The input a semantic names.
    pub fn from_semantic(s: &str) -> Option<ComputeInput> {
        ComputeInput::ALL
            .into_iter()
            .find(|c| c.semantic().eq_ignore_ascii_case(s))
    }

    /// Components of the value (the parameter may take fewer).
    pub fn components(self) -> u32 {
        if self == ComputeInput::GroupIndex {
            1
        } else {
            3
        }
    }

    /// Byte offset of the value in [`ComputeIds`].
    pub fn offset(self) -> i32 {
        (match self {
            ComputeInput::DispatchThreadId => offset_of!(ComputeIds, dispatch_thread_id),
            ComputeInput::GroupId => offset_of!(ComputeIds, group_id),
            ComputeInput::GroupThreadId => offset_of!(ComputeIds, group_thread_id),
            ComputeInput::GroupIndex => offset_of!(ComputeIds, group_index),
        }) as i32
    }
}

/// Binding slots with this bit set are not bindings but resource-array elements chosen at run
/// time (`textures[i]`): generated code keeps their descriptor in a variable.
pub const RESOURCE_ALIAS_BIT: u32 = 1 << 31;

/// D3D12's limits on `[numthreads(x, y, z)]`: x, y ≤ 1024, z ≤ 64, x·y·z ≤ 1024.
pub const MAX_NUMTHREADS: [u32; 3] = [1024, 1024, 64];
/// D3D12's limit on threads per group.
pub const MAX_GROUP_THREADS: u32 = 1024;
/// D3D12's limit on `groupshared` memory per group (D3D12_CS_TGSM_REGISTER_COUNT × 4 bytes).
pub const MAX_GROUPSHARED_BYTES: u32 = 32768;

/// The per-invocation context. Generated code reads only the fields listed in [`ctx_offsets`];
/// the rest belongs to the runtime.
#[derive(Debug)]
#[repr(C)]
pub struct InvocationCtx {
    /// The host function table.
    pub host: *const HostTable,
    /// The bound resources, indexed by binding slot; `resources[-1]` is always a null
    /// descriptor (what an out-of-range resource-array index selects).
    pub resources: *const ResourceDesc,
    /// Runtime-owned state for this invocation (ray, hit, dispatch); opaque to generated code.
    pub runtime: *mut c_void,
    /// The [`crate::Stage`] of the running entry point, as `u32`.
    pub stage: u32,
    /// How many `TraceRay` calls are on the stack above this invocation (ray generation is 0).
    pub depth: u32,
    /// The invocation's `static` globals; set by the entry point's prologue (the runtime passes
    /// null), so that caller and callee never share them.
    pub statics: *mut u8,
    /// The thread group's `groupshared` memory (compute shaders; null elsewhere).
    pub groupshared: *mut u8,
    /// The loop iterations the dispatch thread may still run, shared by all its invocations
    /// (ray generation and every shader its rays run) and calls: generated code loads it at
    /// function entry, counts down in a register, stores it back around calls that may run
    /// other code and before returning, and calls [`HostFn::LoopLimit`] at zero — a watchdog
    /// against endless loops.
    pub loop_budget: *mut u64,
    /// `DispatchRaysIndex()` of the ray-generation thread this invocation serves (the fourth
    /// word pads), read by generated code without a host call.
    pub dispatch_index: [u32; 4],
    /// `DispatchRaysDimensions()`, likewise.
    pub dispatch_dims: [u32; 4],
    /// For hit-group and miss shaders, the ray's system values as words (see
    /// [`ctx_system_value`]): `WorldRayOrigin()`, `RayTMin()`, `WorldRayDirection()`,
    /// `RayTCurrent()` (zero elsewhere).
    pub ray: [u32; 8],
    /// For hit-group shaders: `RayFlags()` (for miss shaders too), `InstanceIndex()`,
    /// `InstanceID()`, `GeometryIndex()`, `PrimitiveIndex()`, `HitKind()`, two pad words.
    pub hit: [u32; 8],
}

impl InvocationCtx {
    /// Sets `dispatch_index` (the pad word 0) with two 8-byte stores. Generated code reads the
    /// index's `xy` as one 8-byte load, and a load that spans two stores is not forwarded from
    /// them: it waits until both have retired (on the processors measured, a stall at every
    /// shader's entry when each word was stored on its own).
    #[inline(always)]
    pub fn set_dispatch_index(&mut self, index: [u32; 3]) {
        let pair = |a: u32, b: u32| {
            let mut w = [0u8; 8];
            w[..4].copy_from_slice(&a.to_ne_bytes());
            w[4..].copy_from_slice(&b.to_ne_bytes());
            u64::from_ne_bytes(w)
        };
        let words = self.dispatch_index.as_mut_ptr() as *mut u64;
        // SAFETY: the field is 16 bytes; the stores need no alignment.
        unsafe {
            words.write_unaligned(pair(index[0], index[1]));
            words.add(1).write_unaligned(pair(index[2], 0));
        }
    }
}

/// Where generated code reads system value `sv` from the context without a host call: the
/// field's byte offset and the stages in which the runtime fills it. In other stages the
/// value goes through [`crate::HostFn::SysVal`], which reports a stage the table does not
/// allow; an intersection shader's `RayTCurrent()` changes as it reports hits, so it is read
/// from the host too.
pub fn ctx_system_value(sv: Intrinsic) -> Option<(i32, StageMask)> {
    use ctx_offsets as o;
    let stages = sv.info().stages;
    let word = |base: i32, i: i32| base + 4 * i;
    let at = match sv {
        Intrinsic::DispatchRaysIndex => o::DISPATCH_INDEX,
        Intrinsic::DispatchRaysDimensions => o::DISPATCH_DIMS,
        Intrinsic::WorldRayOrigin => word(o::RAY, 0),
        Intrinsic::RayTMin => word(o::RAY, 3),
        Intrinsic::WorldRayDirection => word(o::RAY, 4),
        Intrinsic::RayTCurrent => {
            let s = StageMask(stages.0 & !StageMask::of(&[Stage::Intersection]).0);
            return Some((word(o::RAY, 7), s));
        }
        Intrinsic::RayFlags => word(o::HIT, 0),
        Intrinsic::InstanceIndex => word(o::HIT, 1),
        Intrinsic::InstanceID => word(o::HIT, 2),
        Intrinsic::GeometryIndex => word(o::HIT, 3),
        Intrinsic::PrimitiveIndex => word(o::HIT, 4),
        Intrinsic::HitKind => word(o::HIT, 5),
        _ => return None,
    };
    Some((at, stages))
}

/// Byte offsets of [`InvocationCtx`] fields that generated code reads.
pub mod ctx_offsets {
    use super::*;
    /// `host`
    pub const HOST: i32 = offset_of!(InvocationCtx, host) as i32;
    /// `resources`
    pub const RESOURCES: i32 = offset_of!(InvocationCtx, resources) as i32;
    /// `stage`
    pub const STAGE: i32 = offset_of!(InvocationCtx, stage) as i32;
    /// `statics`
    pub const STATICS: i32 = offset_of!(InvocationCtx, statics) as i32;
    /// `groupshared`
    pub const GROUPSHARED: i32 = offset_of!(InvocationCtx, groupshared) as i32;
    /// `loop_budget`
    pub const LOOP_BUDGET: i32 = offset_of!(InvocationCtx, loop_budget) as i32;
    /// `dispatch_index`
    pub const DISPATCH_INDEX: i32 = offset_of!(InvocationCtx, dispatch_index) as i32;
    /// `dispatch_dims`
    pub const DISPATCH_DIMS: i32 = offset_of!(InvocationCtx, dispatch_dims) as i32;
    /// `ray`
    pub const RAY: i32 = offset_of!(InvocationCtx, ray) as i32;
    /// `hit`
    pub const HIT: i32 = offset_of!(InvocationCtx, hit) as i32;
}

/// A scalar type in a host function signature.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AbiType {
    /// A pointer.
    Ptr,
    /// `u32`
    U32,
    /// `f32`
    F32,
}

/// The Rust types a host function may take or return, with their [`AbiType`]: the JIT's
/// Cranelift signature is derived from the same Rust types the runtime's functions have.
pub trait AbiValue {
    /// How the value is passed.
    const TYPE: AbiType;
}

impl AbiValue for u32 {
    const TYPE: AbiType = AbiType::U32;
}

impl AbiValue for f32 {
    const TYPE: AbiType = AbiType::F32;
}

impl<T> AbiValue for *const T {
    const TYPE: AbiType = AbiType::Ptr;
}

impl<T> AbiValue for *mut T {
    const TYPE: AbiType = AbiType::Ptr;
}

/// The function-pointer type of a host function: a runtime call takes the context first and
/// returns a status; a pure function takes and returns plain values.
macro_rules! host_fn_type {
    (ctx ($($arg:ty),*) -> $ret:ty) => {
        unsafe extern "C" fn(*mut InvocationCtx $(, $arg)*) -> $ret
    };
    (pure ($($arg:ty),*) -> $ret:ty) => {
        extern "C" fn($($arg),*) -> $ret
    };
}

/// Whether a host function of this kind takes the context and returns a status.
macro_rules! host_fn_is_ctx {
    (ctx) => {
        true
    };
    (pure) => {
        false
    };
}

/// Generates [`HostFn`], [`HostTable`] and the signatures from one list, so the JIT's call and
/// the runtime's function cannot disagree: both come from the same Rust types.
macro_rules! host_functions {
    ($(
        $(#[doc = $doc:literal])*
        $variant:ident = $field:ident : $kind:ident ($($arg:ty),*) -> $ret:ty;
    )*) => {
        /// The functions generated code may call, in host-table order.
        ///
        /// Every runtime call returns a `u32` status: 0 to continue, anything else a [`Fault`]
        /// code, after which generated code returns that code at once (shader faults are
        /// values, never traps).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[repr(u32)]
        pub enum HostFn {
            $( $(#[doc = $doc])* $variant, )*
        }

        impl HostFn {
            /// Every host function, in table order.
            pub const ALL: &'static [HostFn] = &[$(HostFn::$variant),*];

            /// Whether the first argument is the invocation context and the result a status.
            pub fn is_runtime_call(self) -> bool {
                match self {
                    $(HostFn::$variant => host_fn_is_ctx!($kind),)*
                }
            }

            /// The parameter types (after the leading context pointer, for runtime calls).
            pub fn params(self) -> &'static [AbiType] {
                match self {
                    $(HostFn::$variant => &[$(<$arg as AbiValue>::TYPE),*],)*
                }
            }

            /// The result type.
            pub fn returns(self) -> AbiType {
                match self {
                    $(HostFn::$variant => <$ret as AbiValue>::TYPE,)*
                }
            }

            /// The name of its [`HostTable`] field, for messages.
            pub fn name(self) -> &'static str {
                match self {
                    $(HostFn::$variant => stringify!($field),)*
                }
            }
        }

        /// The host function table: one C function pointer per [`HostFn`], in order.
        #[derive(Debug)]
        #[repr(C)]
        pub struct HostTable {
            $(
                #[doc = concat!("See [`HostFn::", stringify!($variant), "`].")]
                pub $field: host_fn_type!($kind ($($arg),*) -> $ret),
            )*
        }

        /// Byte offset of a host function's pointer in [`HostTable`].
        pub fn host_fn_offset(f: HostFn) -> i32 {
            (match f {
                $(HostFn::$variant => offset_of!(HostTable, $field),)*
            }) as i32
        }
    };
}

host_functions! {
    /// `sysval(ctx, intrinsic, out: *mut u32) -> status`: writes the system value's words
    /// (`intrinsic` is an [`crate::Intrinsic`] as `u32`).
    SysVal = sysval: ctx(u32, *mut u32) -> u32;
    /// `trace_ray(ctx, args: *const TraceRayArgs, payload: *mut u8) -> status`.
    TraceRay = trace_ray: ctx(*const TraceRayArgs, *mut u8) -> u32;
    /// `math1(op, x) -> f32`: a pure one-argument float function ([`MathOp`]); no ctx, no status.
    Math1 = math1: pure(u32, f32) -> f32;
    /// `math2(op, x, y) -> f32`: a pure two-argument float function; no ctx, no status.
    Math2 = math2: pure(u32, f32, f32) -> f32;
    /// `sample(ctx, texture_slot, sampler_slot, u, v, lod, out: *mut f32x4) -> status`.
    Sample = sample: ctx(u32, u32, f32, f32, f32, *mut f32) -> u32;
    /// `report_hit(ctx, t, hit_kind, attributes, attribute_size, accepted: *mut u32) -> status`.
    ReportHit = report_hit: ctx(f32, u32, *const u8, u32, *mut u32) -> u32;
    /// `ignore_hit(ctx) -> status` (always [`Fault::IgnoreHit`] when allowed).
    IgnoreHit = ignore_hit: ctx() -> u32;
    /// `accept_hit_and_end_search(ctx) -> status`.
    AcceptHitAndEndSearch = accept_hit_and_end_search: ctx() -> u32;
    /// `call_shader(ctx, index, param, param_size, param_type) -> status`.
    CallShader = call_shader: ctx(u32, *mut u8, u32, u32) -> u32;
    /// `ray_query(ctx, handle, op, args: *const u32, out: *mut u32) -> status`: every
    /// [`crate::RayQueryOp`]; op `u32::MAX` allocates a query and writes its handle.
    RayQuery = ray_query: ctx(u32, u32, *const u32, *mut u32) -> u32;
    /// `hit_object(ctx, op, hit: *mut HitObjectData, args: *const u32, data: *mut u8,
    /// data_size, data_type, out: *mut u32) -> status`: a [`crate::HitObjectOp`] on the hit
    /// object at `hit`; `data` is a payload or attribute struct of `data_size` bytes whose
    /// layout id is `data_type`.
    HitObject = hit_object: ctx(u32, *mut u8, *const u32, *mut u8, u32, u32, *mut u32) -> u32;
    /// `sample_layers(ctx, texture_slot, sampler_slot, shape, coords: *const f32x4, lod,
    /// out: *mut f32x4) -> status`: `SampleLevel` on a [`crate::TextureShape`] texture.
    SampleLayers = sample_layers: ctx(u32, u32, u32, *const f32, f32, *mut f32) -> u32;
    /// `barrier(ctx, mode) -> status`: a memory barrier ([`barrier`] bits); with
    /// [`barrier::SYNC`] the thread waits until every thread of its group has reached a
    /// synchronising barrier.
    Barrier = barrier: ctx(u32) -> u32;
    /// `printf(ctx, format: *const u8, format_len, args: *const u64, arg_count) -> status`:
    /// prints a line of the invocation's log ([`crate::printf`] describes the words).
    Printf = printf: ctx(*const u8, u32, *const u64, u32) -> u32;
    /// `loop_limit(ctx, file, offset) -> status`: a function call's loops ran out of budget at
    /// the loop that starts at byte `offset` of source file `file` (always a fault).
    LoopLimit = loop_limit: ctx(u32, u32) -> u32;
    /// `gather(ctx, texture_slot, sampler_slot, u, v, channel, out: *mut u32x4) -> status`:
    /// `Texture2D.Gather*` — one channel of the four texels bilinear filtering would blend.
    Gather = gather: ctx(u32, u32, f32, f32, u32, *mut u32) -> u32;
    /// `sample_cmp(ctx, texture_slot, sampler_slot, u, v, compare, out: *mut f32) -> status`:
    /// `Texture2D.SampleCmpLevelZero`: the filtered result of `compare <op> texel.r` over the
    /// texels the sampler's filter reads, `<op>` its comparison function.
    SampleCmp = sample_cmp: ctx(u32, u32, f32, f32, f32, *mut f32) -> u32;
    /// `gather_cmp(ctx, texture_slot, sampler_slot, u, v, channel, compare, out: *mut u32x4)
    /// -> status`: `Texture2D.GatherCmp*`: the four comparisons (1.0 or 0.0) in Gather's order.
    GatherCmp = gather_cmp: ctx(u32, u32, f32, f32, u32, f32, *mut u32) -> u32;
    /// `counter_add(ctx, buffer_slot, delta, old: *mut u32) -> status`: atomically adds `delta`
    /// (+1 or −1 as `u32`) to a structured buffer's hidden counter, writing its old value.
    CounterAdd = counter_add: ctx(u32, u32, *mut u32) -> u32;
    /// `wave(ctx, intrinsic, kind, site: *const u32, site_words, args: *const u32,
    /// out: *mut u32) -> status`: a wave or quad intrinsic (an [`crate::Intrinsic`] as `u32`)
    /// over the lanes that reach the same dynamic instance of it. `site` is a list of word
    /// pairs: for each enclosing loop that reaches wave intrinsics (file, offset) and
    /// (`u32::MAX`, iteration), then (file, offset) of the call; `kind` is
    /// [`WaveKind`]`::to_u32` of the value operand; `args` holds the value in words 0..8 and
    /// the lane or mask in 8..12; `out` receives up to 8 words.
    Wave = wave: ctx(u32, u32, *const u32, u32, *const u32, *mut u32) -> u32;
    /// `wave_call(ctx, site: *const u32, site_words) -> status`: the thread calls a function
    /// that reaches a wave intrinsic, from `site` (as for [`HostFn::Wave`]); 0 words: it
    /// returned. Lanes meet at a wave intrinsic only when they reached it through the same
    /// dynamic calls.
    WaveCall = wave_call: ctx(*const u32, u32) -> u32;
}

/// Words of the argument buffer of [`HostFn::Wave`]: the value (up to four 64-bit
/// components), then the lane index or `uint4` mask.
pub const WAVE_ARG_WORDS: usize = 12;
/// Where the lane index or mask starts in that buffer.
pub const WAVE_EXTRA_WORD: usize = 8;

/// The value operand of a wave intrinsic, as passed to [`HostFn::Wave`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WaveKind {
    /// Its scalar kind.
    pub scalar: crate::ElemScalar,
    /// 1 to 4 components (0 when the intrinsic takes no value).
    pub components: u8,
}

impl WaveKind {
    /// The `kind` argument.
    pub fn to_u32(self) -> u32 {
        self.scalar as u32 | (self.components as u32) << 8
    }

    /// Decodes a `kind` argument.
    pub fn from_u32(v: u32) -> Option<WaveKind> {
        let scalar = *crate::ElemScalar::VALUES.get((v & 0xFF) as usize)?;
        let components = (v >> 8) as u8;
        (components <= 4).then_some(WaveKind { scalar, components })
    }
}

/// The float functions behind [`HostFn::Math1`] and [`HostFn::Math2`] (Cranelift has no
/// transcendental instructions). Their definitions follow DXC's lowering (fact sheet §9.6).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
#[allow(missing_docs)]
pub enum MathOp {
    Sin = 0,
    Cos = 1,
    Tan = 2,
    Asin = 3,
    Acos = 4,
    Atan = 5,
    Sinh = 6,
    Cosh = 7,
    Tanh = 8,
    Exp2 = 9,
    Log2 = 10,
    /// `atan2(y, x)` (two arguments)
    Atan2 = 11,
    /// `f32tof16` bits as f32-encoded u32 (one argument; the result is u32 bits)
    F32ToF16 = 12,
    /// `f16tof32` from u32 bits passed as f32 bits
    F16ToF32 = 13,
    /// `exp(x)` by the host's `expf` (`math = "precise"`)
    Exp = 14,
    /// `log(x)` by the host's `logf` (`math = "precise"`)
    Log = 15,
    /// `log10(x)` by the host's `log10f` (`math = "precise"`)
    Log10 = 16,
    /// `pow(x, y)` by the host's `powf`, with DXIL's NaN for `x < 0` and for `pow(0, 0)`
    /// (two arguments; `math = "precise"`)
    Pow = 17,
}

impl MathOp {
    /// Evaluates a one-argument op.
    pub fn eval1(op: u32, x: f32) -> f32 {
        match op {
            0 => x.sin(),
            1 => x.cos(),
            2 => x.tan(),
            3 => x.asin(),
            4 => x.acos(),
            5 => x.atan(),
            6 => x.sinh(),
            7 => x.cosh(),
            8 => x.tanh(),
            9 => x.exp2(),
            10 => x.log2(),
            12 => f32::from_bits(f32_to_f16_bits(x) as u32),
            13 => f16_bits_to_f32(x.to_bits() as u16),
            14 => x.exp(),
            15 => x.ln(),
            16 => x.log10(),
            _ => f32::NAN,
        }
    }

    /// Evaluates a two-argument op.
    pub fn eval2(op: u32, x: f32, y: f32) -> f32 {
        match op {
            11 => x.atan2(y),
            // DXIL's pow is exp2(y·log2 x): NaN for negative x and for 0⁰.
            17 if x < 0.0 || (x == 0.0 && y == 0.0) => f32::NAN,
            17 => x.powf(y),
            _ => f32::NAN,
        }
    }
}

/// `f32tof16`: D3D rounds toward zero and clamps finite overflow to ±65504 (fact sheet §9.3).
pub fn f32_to_f16_bits(x: f32) -> u16 {
    let bits = x.to_bits();
    let sign = ((bits >> 16) & 0x8000) as u16;
    if x.is_nan() {
        return sign | 0x7E00;
    }
    let a = x.abs();
    if a.is_infinite() {
        return sign | 0x7C00;
    }
    if a >= 65504.0 {
        return sign | 0x7BFF;
    }
    if a < 5.960_464_5e-8 {
        return sign; // below the smallest subnormal half: truncates to zero
    }
    let e = ((bits >> 23) & 0xFF) as i32 - 127;
    let m = bits & 0x7F_FFFF;
    if e >= -14 {
        // Normal half: drop the low 13 mantissa bits (toward zero).
        sign | (((e + 15) as u16) << 10) | (m >> 13) as u16
    } else {
        // Subnormal half: value = m_half * 2^-24.
        let full = m | 0x80_0000;
        let shift = (-14 - e) as u32 + 13;
        sign | (full >> shift) as u16
    }
}

/// `f16tof32` of the low 16 bits.
pub fn f16_bits_to_f32(h: u16) -> f32 {
    let sign = ((h as u32) & 0x8000) << 16;
    let e = ((h >> 10) & 0x1F) as u32;
    let m = (h & 0x3FF) as u32;
    let bits = match (e, m) {
        (0, 0) => sign,
        (0, m) => {
            // Subnormal: normalize.
            let v = m as f32 * (1.0 / 16_777_216.0);
            return if sign != 0 { -v } else { v };
        }
        (31, 0) => sign | 0x7F80_0000,
        (31, m) => sign | 0x7FC0_0000 | (m << 13),
        (e, m) => sign | ((e + 112) << 23) | (m << 13),
    };
    f32::from_bits(bits)
}

/// The `mode` bits of [`HostFn::Barrier`].
pub mod barrier {
    /// Wait for the whole thread group (`…WithGroupSync`).
    pub const SYNC: u32 = 1;
    /// Order buffer and texture accesses too (`Device…`, `All…`).
    pub const DEVICE: u32 = 2;
}

/// The signature of every compiled entry point:
/// `entry(ctx, payload_or_param, attributes) -> status`.
pub type EntryFn = unsafe extern "C" fn(*mut InvocationCtx, *mut u8, *const u8) -> u32;

/// Status codes returned by host functions and entry points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum Fault {
    /// No fault.
    None = 0,
    /// The runtime recorded an error for this invocation; it holds the details.
    Runtime = 1,
    /// A host function was called from a stage that the intrinsic table does not allow.
    StageViolation = 2,
    /// `IgnoreHit()` ended the any-hit shader (control flow, not an error).
    IgnoreHit = 3,
    /// `AcceptHitAndEndSearch()` ended the any-hit shader (control flow, not an error).
    AcceptHitAndEndSearch = 4,
    /// The search ended inside `ReportHit`, which ends the intersection shader (control flow).
    EndSearch = 5,
    /// Another thread of the group faulted while this one waited at a barrier: the group is
    /// being stopped (control flow; the other thread's fault is the one reported).
    GroupAborted = 6,
}

/// Bytes of an `HitKind` front/back triangle value, for the runtime.
pub mod hit_kind {
    /// `HIT_KIND_TRIANGLE_FRONT_FACE`
    pub const TRIANGLE_FRONT_FACE: u32 = 254;
    /// `HIT_KIND_TRIANGLE_BACK_FACE`
    pub const TRIANGLE_BACK_FACE: u32 = 255;
}

const _: () = assert!(std::mem::size_of::<RayDesc>() == 32);
const _: () = assert!(std::mem::size_of::<ResourceDesc>() == 40);
const _: () = assert!(offset_of!(HostTable, trace_ray) == 8);
const _: () = assert!(offset_of!(HostTable, math2) == 24);
// One pointer per host function, in `HostFn` order, no padding.
const _: () =
    assert!(std::mem::size_of::<HostTable>() == HostFn::ALL.len() * std::mem::size_of::<usize>());
