//! Shader execution reordering (DXR 1.2): the `dx::HitObject` operations that need the
//! runtime, and `dx::MaybeReorderThread`. A hit object is a [`HitObjectData`] in the
//! invocation's memory; getters are loads in generated code, so every field is filled here
//! with what its getter returns (`spec/pipeline.md`, "Shader execution reordering").

use crate::group::wait_at_reorder;
use crate::host::{host_fns, stage_allowed, Inv};
use crate::trace::{check_depth, shade, traverse, HitInfo, Traversal};
use dxr_abi::{
    hit_object_kind as kind, HitObjectData, HitObjectOp, InvocationCtx, RayDesc, TraceRayArgs,
};
use dxr_scene::{RayInput, Tlas};

fn rows(m: &[[f32; 4]; 3]) -> [f32; 12] {
    let mut out = [0.0; 12];
    for r in 0..3 {
        out[r * 4..r * 4 + 4].copy_from_slice(&m[r]);
    }
    out
}

/// A ray from its 8 words in `RayDesc` order.
fn ray_of(w: &[u32]) -> RayInput {
    let f = |i: usize| f32::from_bits(w[i]);
    RayInput {
        origin: [f(0), f(1), f(2)],
        tmin: f(3),
        direction: [f(4), f(5), f(6)],
        tmax: f(7),
    }
}

/// A miss of `ray` with miss record `miss`.
fn miss(flags: u32, miss: u32, ray: &RayInput, accel: u32) -> HitObjectData {
    HitObjectData {
        kind: kind::MISS,
        ray_flags: flags,
        origin: ray.origin,
        tmin: ray.tmin,
        direction: ray.direction,
        t: ray.tmax,
        shader_table_index: miss & 0xFFFF,
        has_record: 1,
        object_origin: ray.origin,
        object_direction: ray.direction,
        accel,
        ..HitObjectData::default()
    }
}

/// A hit of `ray` in `tlas` (bound at `accel`).
fn hit(flags: u32, h: &HitInfo, ray: &RayInput, tlas: &Tlas, accel: u32) -> HitObjectData {
    let inst = &tlas.instances[h.instance as usize];
    let o = tlas.object_ray(h.instance, ray);
    HitObjectData {
        kind: kind::HIT,
        ray_flags: flags,
        origin: ray.origin,
        tmin: ray.tmin,
        direction: ray.direction,
        t: h.t,
        instance_index: h.instance,
        instance_id: inst.desc.id & 0xFF_FFFF,
        geometry_index: h.geometry,
        primitive_index: h.primitive,
        hit_kind: h.kind,
        shader_table_index: h.hit_group,
        has_record: 1,
        attr_size: h.attr_size,
        object_origin: o.origin,
        object_direction: o.direction,
        object_to_world: HitObjectData::stored(rows(&inst.desc.transform)),
        world_to_object: HitObjectData::stored(rows(&inst.world_to_object)),
        attrs: h.attrs,
        accel,
    }
}

/// The order `MaybeReorderThread` sorts threads in (`spec/pipeline.md`): hits before misses
/// before NOP objects, then by shader table index, then by the hint's `bits` low bits, then
/// by instance and primitive; with no object, by the hint alone.
pub(crate) fn reorder_key(d: Option<&HitObjectData>, hint: u32, bits: u32) -> u128 {
    let hint = if bits >= 32 {
        hint
    } else {
        hint & ((1u32 << bits) - 1)
    } as u128;
    let Some(d) = d else {
        return hint;
    };
    let class: u128 = match d.kind {
        kind::HIT => 0,
        kind::MISS => 1,
        _ => 2,
    };
    let record = if d.has_record != 0 {
        d.shader_table_index & 0x0FFF_FFFF
    } else {
        0
    } as u128;
    (class << 120)
        | (record << 88)
        | (hint << 56)
        | ((d.instance_index & 0xFF_FFFF) as u128) << 32
        | d.primitive_index as u128
}

/// The bytes of a record's local root table: its local constant buffers in binding order
/// ([policy]: dxr-run's records hold constant buffers, not a D3D12 root signature layout).
fn local_table(local: &[(u32, Vec<u8>)]) -> Vec<u8> {
    let mut sorted: Vec<&(u32, Vec<u8>)> = local.iter().collect();
    sorted.sort_by_key(|(slot, _)| *slot);
    sorted.iter().flat_map(|(_, b)| b.iter().copied()).collect()
}

host_fns! {
    fn host_hit_object(
        ctx,
        inv,
        op: u32,
        object: *mut u8,
        args: *const u32,
        data: *mut u8,
        size: u32,
        type_id: u32,
        out: *mut u32,
    ) for HitObject {
        let Some(op) = HitObjectOp::from_u32(op) else {
            return inv.fail(format!("unknown hit object operation {op} (a compiler bug)"));
        };
        if let Err(s) = stage_allowed(ctx, inv, op.intrinsic()) {
            return s;
        }
        // SAFETY: generated code passes a 16-word argument buffer, the object (a
        // HitObjectData-shaped struct) or null, a `size`-byte struct or null, and a result word.
        let args = unsafe { std::slice::from_raw_parts(args, 16) };
        let obj = object as *mut HitObjectData;
        // The object may sit at any 4-byte boundary of the shader's memory.
        let current = (!obj.is_null()).then(|| unsafe { obj.read_unaligned() });
        match run(ctx, inv, op, args, current, data, size, type_id) {
            Ok(Done::Object(d)) if !obj.is_null() => {
                unsafe { obj.write_unaligned(d) };
                0
            }
            Ok(Done::Object(_)) => inv.fail(format!("{op:?} without a hit object (a compiler bug)")),
            Ok(Done::Word(w)) => {
                unsafe { *out = w };
                0
            }
            Ok(Done::Nothing) => 0,
            Err(status) => status,
        }
    }
}

// Returned once per call and written straight back: boxing the object would allocate per call.
#[allow(clippy::large_enum_variant)]
enum Done {
    Object(HitObjectData),
    Word(u32),
    Nothing,
}

#[allow(clippy::too_many_arguments)]
fn run(
    ctx: &InvocationCtx,
    inv: &Inv,
    op: HitObjectOp,
    args: &[u32],
    obj: Option<HitObjectData>,
    data: *mut u8,
    size: u32,
    type_id: u32,
) -> Result<Done, u32> {
    let shared = inv.shared;
    let traced = inv.traced();
    let need = |o: Option<HitObjectData>| {
        o.ok_or_else(|| inv.fail(format!("{op:?} without a hit object (a compiler bug)")))
    };
    match op {
        HitObjectOp::TraceRay => {
            let r = ray_of(&args[6..14]);
            let a = TraceRayArgs {
                accel_slot: args[0],
                ray_flags: args[1],
                instance_mask: args[2],
                ray_contribution: args[3],
                geometry_multiplier: args[4],
                miss_index: args[5],
                payload_size: size,
                payload_type: type_id,
                ray: RayDesc {
                    origin: r.origin,
                    tmin: r.tmin,
                    direction: r.direction,
                    tmax: r.tmax,
                },
            };
            let t = traverse(ctx, inv, &a, data, dxr_abi::Intrinsic::HitObjectTraceRay)?;
            let d = match (&t.committed, t.tlas) {
                (Some(h), Some(tlas)) => hit(a.ray_flags, h, &t.ray, tlas, a.accel_slot),
                _ => miss(a.ray_flags, a.miss_index, &t.ray, a.accel_slot),
            };
            if traced {
                inv.trace_line(
                    ctx.depth,
                    format!(
                        "HitObject::TraceRay: {} (no closest-hit or miss shader runs)",
                        describe(&d)
                    ),
                );
            }
            Ok(Done::Object(d))
        }
        HitObjectOp::MakeMiss => {
            let ray = ray_of(&args[2..10]);
            Ok(Done::Object(miss(args[0], args[1], &ray, u32::MAX)))
        }
        HitObjectOp::FromRayQuery => {
            let c = crate::ray_query::committed(inv, args[0]).map_err(|m| inv.fail(m))?;
            let Some(h) = c.hit else {
                return Ok(Done::Object(HitObjectData::default()));
            };
            let Some(tlas) = shared.bindings.accel(c.accel).map(|a| &a.tlas) else {
                return Ok(Done::Object(HitObjectData::default()));
            };
            let mut info = HitInfo {
                t: h.t,
                instance: h.instance,
                geometry: h.geometry,
                primitive: h.primitive,
                kind: args[1],
                hit_group: 0,
                attrs: [0; 8],
                attr_size: 0,
            };
            match h.triangle {
                Some((bary, front)) => {
                    info.kind = if front {
                        dxr_abi::hit_kind::TRIANGLE_FRONT_FACE
                    } else {
                        dxr_abi::hit_kind::TRIANGLE_BACK_FACE
                    };
                    info.attrs[0] = bary[0].to_bits();
                    info.attrs[1] = bary[1].to_bits();
                    info.attr_size = 8;
                }
                None if !data.is_null() => {
                    let n = (size as usize).min(32) / 4;
                    // SAFETY: `data` is the caller's `size`-byte attribute struct.
                    let src = unsafe { std::slice::from_raw_parts(data as *const u32, n) };
                    info.attrs[..n].copy_from_slice(src);
                    info.attr_size = size;
                }
                None => {}
            }
            let mut d = hit(c.flags, &info, &c.ray, tlas, c.accel);
            // Bound to no record until SetShaderTableIndex.
            d.has_record = 0;
            d.shader_table_index = 0;
            Ok(Done::Object(d))
        }
        HitObjectOp::SetShaderTableIndex => {
            let mut d = need(obj)?;
            match d.kind {
                kind::HIT => d.shader_table_index = args[0] & 0x0FFF_FFFF,
                kind::MISS => d.shader_table_index = args[0] & 0xFFFF,
                _ => return Ok(Done::Nothing),
            }
            d.has_record = 1;
            Ok(Done::Object(d))
        }
        HitObjectOp::LoadLocalRootTableConstant => {
            let d = need(obj)?;
            if d.kind == kind::NOP || d.has_record == 0 {
                return Ok(Done::Word(0));
            }
            let p = shared.pipeline;
            let local = match d.kind {
                kind::HIT => p
                    .hit_groups
                    .get(d.shader_table_index as usize)
                    .and_then(|g| g.as_ref())
                    .map(|g| &g.local),
                _ => p
                    .miss
                    .get(d.shader_table_index as usize)
                    .and_then(|r| r.as_ref())
                    .map(|r| &r.local),
            };
            let table = local.map(|l| local_table(l)).unwrap_or_default();
            let o = args[0] as usize;
            match table.get(o..o + 4) {
                Some(b) if o.is_multiple_of(4) => Ok(Done::Word(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))),
                _ => Err(inv.fail(format!(
                    "LoadLocalRootTableConstant({o}) on {} record {}: its local root table has {} bytes (its local constant buffers); the offset must be a multiple of 4 inside it",
                    if d.kind == kind::HIT { "hit group" } else { "miss" },
                    d.shader_table_index,
                    table.len()
                ))),
            }
        }
        HitObjectOp::GetAttributes => {
            let d = need(obj)?;
            // SAFETY: `data` is the caller's `size`-byte attribute struct.
            let dst =
                unsafe { std::slice::from_raw_parts_mut(data as *mut u32, size as usize / 4) };
            if d.kind != kind::HIT {
                dst.fill(0);
                return Ok(Done::Nothing);
            }
            if size != d.attr_size {
                return Err(inv.fail(format!(
                    "GetAttributes reads a {size}-byte struct, but the hit committed {}-byte attributes: the types must match",
                    d.attr_size
                )));
            }
            let n = dst.len().min(8);
            dst[..n].copy_from_slice(&d.attrs[..n]);
            Ok(Done::Nothing)
        }
        HitObjectOp::Invoke => {
            let d = need(obj)?;
            if d.kind == kind::NOP || d.has_record == 0 {
                if traced {
                    inv.trace_line(
                        ctx.depth,
                        format!("HitObject::Invoke: {}: no shader runs", describe(&d)),
                    );
                }
                return Ok(Done::Nothing);
            }
            check_depth(ctx, inv, dxr_abi::Intrinsic::HitObjectInvoke)?;
            let p = shared.pipeline;
            if d.kind == kind::HIT && d.shader_table_index as usize >= p.hit_groups.len() {
                return Err(inv.fail(format!(
                    "HitObject::Invoke: hit group record {} is outside the hit group table ({} records)",
                    d.shader_table_index,
                    p.hit_groups.len()
                )));
            }
            if traced {
                inv.trace_line(ctx.depth, format!("HitObject::Invoke: {}", describe(&d)));
            }
            let tlas = shared.bindings.accel(d.accel).map(|a| &a.tlas);
            let committed = (d.kind == kind::HIT).then_some(HitInfo {
                t: d.t,
                instance: d.instance_index,
                geometry: d.geometry_index,
                primitive: d.primitive_index,
                kind: d.hit_kind,
                hit_group: d.shader_table_index,
                attrs: d.attrs,
                attr_size: d.attr_size,
            });
            // A hit on no structure (its binding gone) has no instance to show its shaders.
            let committed = committed
                .filter(|h| tlas.is_some_and(|t| (h.instance as usize) < t.instances.len()));
            if d.kind == kind::HIT && committed.is_none() {
                return Err(inv.fail(
                    "HitObject::Invoke: the hit's acceleration structure is not bound".into(),
                ));
            }
            let args = TraceRayArgs {
                accel_slot: d.accel,
                ray_flags: d.ray_flags,
                miss_index: d.shader_table_index,
                payload_size: size,
                payload_type: type_id,
                ..TraceRayArgs::default()
            };
            let t = Traversal {
                committed,
                tlas,
                ray: RayInput {
                    origin: d.origin,
                    direction: d.direction,
                    tmin: d.tmin,
                    tmax: d.t,
                },
                depth: ctx.depth + 1,
            };
            match shade(inv, &args, data, &t) {
                0 => Ok(Done::Nothing),
                s => Err(s),
            }
        }
        HitObjectOp::Reorder => {
            let with = args[0] != 0;
            let d = if with { Some(need(obj)?) } else { None };
            let key = reorder_key(d.as_ref(), args[1], args[2]);
            if traced {
                inv.trace_line(
                    ctx.depth,
                    format!(
                        "MaybeReorderThread({}hint {:#x}, {} bits): sort key {key:#x}",
                        d.as_ref()
                            .map_or(String::new(), |d| format!("{}, ", describe(d))),
                        args[1],
                        args[2]
                    ),
                );
            }
            // SAFETY: `group` is null or the link of the coroutine running this thread.
            if let (true, Some(link)) = (shared.reorder, unsafe { inv.group.as_ref() }) {
                inv.thread.borrow_mut().counts.reorders += 1;
                wait_at_reorder(link, key);
            }
            Ok(Done::Nothing)
        }
    }
}

/// A hit object for trace lines.
fn describe(d: &HitObjectData) -> String {
    match d.kind {
        kind::HIT => format!(
            "hit instance {} geometry {} primitive {} t={} hit kind {} hit group {}",
            d.instance_index,
            d.geometry_index,
            d.primitive_index,
            d.t,
            d.hit_kind,
            if d.has_record != 0 {
                d.shader_table_index.to_string()
            } else {
                "none".into()
            }
        ),
        kind::MISS => format!("miss (miss record {})", d.shader_table_index),
        _ => "NOP".into(),
    }
}
