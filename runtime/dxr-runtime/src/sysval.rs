//! System values (`DispatchRaysIndex()`, `WorldRayOrigin()`, …) read through `HostFn::SysVal`.

use crate::host::{host_fns, stage_allowed, stage_of, Inv};
use dxr_abi::{Intrinsic, InvocationCtx, Stage};
use dxr_scene::PreparedInstance;

host_fns! {
    fn host_sysval(ctx, inv, idx: u32, out: *mut u32)
        for SysVal
    {
        // SAFETY: generated code passes the ctx it was given, whose `runtime` is an `Inv`.
        let Some(intrinsic) = Intrinsic::from_u32(idx) else {
            return inv.fail(format!("the shader asked for system value #{idx}, which the intrinsic table does not have (a compiler bug)"));
        };
        if let Err(s) = stage_allowed(ctx, inv, intrinsic) {
            return s;
        }
        let info = intrinsic.info();
        let words = sysval_words(ctx, inv, intrinsic);
        match words {
            Some(w) => {
                // SAFETY: generated code provides room for `info.returns.words()` words.
                let out = unsafe { std::slice::from_raw_parts_mut(out, info.returns.words()) };
                out.copy_from_slice(&w[..info.returns.words()]);
                0
            }
            None => inv.fail(format!("`{}` has no value in this invocation", info.name)),
        }
    }
}

pub(crate) fn f(v: f32) -> u32 {
    v.to_bits()
}

/// Writes a 3×4 matrix as 12 words, row-major or (for the 4x3 forms) transposed.
#[allow(clippy::needless_range_loop)] // matrix index arithmetic
pub(crate) fn put_matrix(w: &mut [u32; 12], m: &[[f32; 4]; 3], transpose: bool) {
    for r in 0..3 {
        for c in 0..4 {
            let i = if transpose { c * 3 + r } else { r * 4 + c };
            w[i] = m[r][c].to_bits();
        }
    }
}

pub(crate) fn sysval_words(ctx: &InvocationCtx, inv: &Inv, sv: Intrinsic) -> Option<[u32; 12]> {
    use Intrinsic as I;
    let mut w = [0u32; 12];
    let stage = stage_of(ctx);
    let ray = inv.ray().copied();
    let hit = inv.hit().copied();
    let put3 = |w: &mut [u32; 12], v: [u32; 3]| w[..3].copy_from_slice(&v);
    let instance =
        || -> Option<&PreparedInstance> { Some(&inv.tlas?.instances[hit?.instance as usize]) };
    if let Some((offset, stages)) = dxr_abi::ctx_system_value(sv) {
        if stages.contains(stage) {
            // Filled in when the invocation started (`trace::invoke`): read as generated code
            // reads it, so the value has one definition.
            let n = sv.info().returns.words();
            let base = ctx as *const InvocationCtx as *const u8;
            for (i, word) in w[..n].iter_mut().enumerate() {
                // SAFETY: the table's offsets are of `u32` words inside `InvocationCtx`.
                *word = unsafe { (base.add(offset as usize + 4 * i) as *const u32).read() };
            }
            return Some(w);
        }
    }
    match sv {
        I::ObjectRayOrigin | I::ObjectRayDirection => {
            let o = inv.tlas?.object_ray(hit?.instance, &ray?.ray);
            put3(
                &mut w,
                if sv == I::ObjectRayOrigin {
                    o.origin
                } else {
                    o.direction
                }
                .map(f),
            );
        }
        // An intersection shader's RayTCurrent is the closest committed t so far (it changes as
        // ReportHit commits), so the context does not hold it.
        // SAFETY: `trace` is set only while the TraceRay that owns it is running.
        I::RayTCurrent if stage == Stage::Intersection && !inv.trace.is_null() => {
            w[0] = f(unsafe { (*inv.trace).tmax })
        }
        // Read from the context above in every stage that has them.
        I::DispatchRaysIndex
        | I::DispatchRaysDimensions
        | I::WorldRayOrigin
        | I::WorldRayDirection
        | I::RayTMin
        | I::RayTCurrent
        | I::RayFlags
        | I::InstanceIndex
        | I::InstanceID
        | I::GeometryIndex
        | I::PrimitiveIndex
        | I::HitKind => return None,
        I::ObjectToWorld3x4 | I::ObjectToWorld => {
            put_matrix(&mut w, &instance()?.desc.transform, false)
        }
        I::ObjectToWorld4x3 => put_matrix(&mut w, &instance()?.desc.transform, true),
        I::WorldToObject3x4 | I::WorldToObject => {
            put_matrix(&mut w, &instance()?.world_to_object, false)
        }
        I::WorldToObject4x3 => put_matrix(&mut w, &instance()?.world_to_object, true),
        // Not system values: they have host functions of their own.
        I::TraceRay
        | I::ReportHit
        | I::IgnoreHit
        | I::AcceptHitAndEndSearch
        | I::CallShader
        | I::RayQuery
        | I::HitObject
        | I::HitObjectTraceRay
        | I::HitObjectInvoke
        | I::HitObjectFromRayQuery
        | I::HitObjectMakeMiss
        | I::HitObjectMakeNop
        | I::MaybeReorderThread
        | I::Printf
        | I::Groupshared
        | I::GroupMemoryBarrier
        | I::GroupMemoryBarrierWithGroupSync
        | I::DeviceMemoryBarrier
        | I::DeviceMemoryBarrierWithGroupSync
        | I::AllMemoryBarrier
        | I::AllMemoryBarrierWithGroupSync
        | I::WaveGetLaneCount
        | I::WaveGetLaneIndex
        | I::WaveIsFirstLane
        | I::WaveActiveAnyTrue
        | I::WaveActiveAllTrue
        | I::WaveActiveBallot
        | I::WaveReadLaneFirst
        | I::WaveReadLaneAt
        | I::WaveActiveAllEqual
        | I::WaveActiveCountBits
        | I::WaveActiveSum
        | I::WaveActiveProduct
        | I::WaveActiveMin
        | I::WaveActiveMax
        | I::WaveActiveBitAnd
        | I::WaveActiveBitOr
        | I::WaveActiveBitXor
        | I::WavePrefixCountBits
        | I::WavePrefixSum
        | I::WavePrefixProduct
        | I::WaveMatch
        | I::WaveMultiPrefixSum
        | I::WaveMultiPrefixProduct
        | I::WaveMultiPrefixCountBits
        | I::WaveMultiPrefixBitAnd
        | I::WaveMultiPrefixBitOr
        | I::WaveMultiPrefixBitXor
        | I::QuadReadAcrossX
        | I::QuadReadAcrossY
        | I::QuadReadAcrossDiagonal
        | I::QuadReadLaneAt
        | I::QuadAny
        | I::QuadAll => return None,
    }
    Some(w)
}
