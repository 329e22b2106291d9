//! `#[repr(C)]` layouts shared by JIT code and the runtime, and the host function table.
//!
//! JIT code receives one [`InvocationCtx`] pointer per shader invocation. It reads resource
//! descriptors through `ctx.resources` and calls the runtime through `ctx.host`, a table of function
//! pointers indexed by [`HostFn`]; no absolute address is ever baked into generated code. Payload
//! and attributes travel by pointer so that a later SIMD or ray-stream mode can keep this ABI.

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

/// Byte offsets of [`ResourceDesc`] fields that generated code reads.
pub mod resource_desc_offsets {
    use super::*;
    /// `data`
    pub const DATA: i32 = offset_of!(ResourceDesc, data) as i32;
    /// `len`
    pub const LEN: i32 = offset_of!(ResourceDesc, len) as i32;
    /// `width`
    pub const WIDTH: i32 = offset_of!(ResourceDesc, width) as i32;
    /// `height`
    pub const HEIGHT: i32 = offset_of!(ResourceDesc, height) as i32;
    /// Size of one descriptor.
    pub const SIZE: i32 = std::mem::size_of::<ResourceDesc>() as i32;
}

/// The per-invocation context. Generated code reads only the fields listed in [`ctx_offsets`];
/// the rest belongs to the runtime.
#[derive(Debug)]
#[repr(C)]
pub struct InvocationCtx {
    /// The host function table.
    pub host: *const HostTable,
    /// The bound resources, indexed by binding slot.
    pub resources: *const ResourceDesc,
    /// Runtime-owned state for this invocation (ray, hit, dispatch); opaque to generated code.
    pub runtime: *mut c_void,
    /// The [`crate::Stage`] of the running entry point, as `u32`.
    pub stage: u32,
    /// How many `TraceRay` calls are on the stack above this invocation (ray generation is 0).
    pub depth: u32,
}

/// Byte offsets of [`InvocationCtx`] fields that generated code reads.
pub mod ctx_offsets {
    use super::*;
    /// `host`
    pub const HOST: i32 = offset_of!(InvocationCtx, host) as i32;
    /// `resources`
    pub const RESOURCES: i32 = offset_of!(InvocationCtx, resources) as i32;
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

/// The functions generated code may call, in host-table order.
///
/// Every host function returns a `u32` status: 0 to continue, anything else a [`Fault`] code,
/// after which generated code returns that code at once (shader faults are values, never traps).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum HostFn {
    /// `sysval(ctx, intrinsic_index, out: *mut u32) -> status`: writes the system value's words.
    SysVal = 0,
    /// `trace_ray(ctx, args: *const TraceRayArgs, payload: *mut u8) -> status`.
    TraceRay = 1,
}

impl HostFn {
    /// Every host function, in table order.
    pub const ALL: [HostFn; 2] = [HostFn::SysVal, HostFn::TraceRay];

    /// The parameter types after the leading context pointer.
    pub fn params(self) -> &'static [AbiType] {
        match self {
            HostFn::SysVal => &[AbiType::U32, AbiType::Ptr],
            HostFn::TraceRay => &[AbiType::Ptr, AbiType::Ptr],
        }
    }
}

/// The host function table: one C function pointer per [`HostFn`], in order.
#[derive(Debug)]
#[repr(C)]
pub struct HostTable {
    /// See [`HostFn::SysVal`].
    pub sysval: unsafe extern "C" fn(*mut InvocationCtx, u32, *mut u32) -> u32,
    /// See [`HostFn::TraceRay`].
    pub trace_ray: unsafe extern "C" fn(*mut InvocationCtx, *const TraceRayArgs, *mut u8) -> u32,
}

/// Byte offset of a host function's pointer in [`HostTable`].
pub fn host_fn_offset(f: HostFn) -> i32 {
    (f as usize * std::mem::size_of::<usize>()) as i32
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
