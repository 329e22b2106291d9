//! `TraceRay` and what runs inside it: opacity and culling, any-hit, intersection and
//! `ReportHit`, closest-hit and miss; `CallShader`.

use crate::host::{host_fns, stage_of, Inv, HOST};
use dxr_abi::{ray_flags, EntryPoint, Fault, Intrinsic, InvocationCtx, Stage, TraceRayArgs};
use dxr_scene::{Decision, RayInput, Tlas};
use std::ffi::c_void;

#[derive(Clone, Copy)]
pub(crate) struct RayState {
    /// The world-space ray as passed to TraceRay.
    pub(crate) ray: RayInput,
    pub(crate) flags: u32,
}

/// A hit being considered (any-hit, intersection) or committed (closest-hit).
#[derive(Clone, Copy, Debug)]
pub(crate) struct HitInfo {
    pub(crate) t: f32,
    pub(crate) instance: u32,
    pub(crate) geometry: u32,
    pub(crate) primitive: u32,
    pub(crate) kind: u32,
    pub(crate) hit_group: u32,
    pub(crate) attrs: [u32; 8],
    /// Bytes of `attrs` committed (8 for a triangle's barycentrics).
    pub(crate) attr_size: u32,
}

impl HitInfo {
    /// A candidate of instance, geometry and primitive in hit group `hit_group`, not yet placed.
    fn candidate(instance: u32, geometry: u32, primitive: u32, hit_group: u32) -> HitInfo {
        HitInfo {
            t: 0.0,
            instance,
            geometry,
            primitive,
            kind: 0,
            hit_group,
            attrs: [0; 8],
            attr_size: 0,
        }
    }

    /// The triangle hit at `t`: its hit kind from the facing (after instance flags), the
    /// barycentrics as the attributes.
    fn triangle(mut self, t: f32, barycentrics: [f32; 2], front: bool) -> HitInfo {
        self.t = t;
        self.kind = if front {
            dxr_abi::hit_kind::TRIANGLE_FRONT_FACE
        } else {
            dxr_abi::hit_kind::TRIANGLE_BACK_FACE
        };
        self.attrs[0] = barycentrics[0].to_bits();
        self.attrs[1] = barycentrics[1].to_bits();
        self.attr_size = 8;
        self
    }
}

/// RayContribution + Multiplier × GeometryIndex + InstanceContribution (§4).
fn hit_group_index(args: &TraceRayArgs, geometry: u32, inst: &dxr_scene::Instance) -> u32 {
    (args.ray_contribution & 0xF)
        + (args.geometry_multiplier & 0xF) * geometry
        + (inst.contribution & 0xFF_FFFF)
}

/// Whether a triangle faces the ray after the instance's winding flag, from its object-space
/// facing (clockwise is front, fact sheet §5.7).
fn front_facing(inst: &dxr_scene::Instance, object_front: bool) -> bool {
    object_front ^ (inst.flags & INSTANCE_FRONT_CCW != 0)
}

/// The running TraceRay, reachable from an intersection shader's ReportHit.
pub(crate) struct TraceState<'a> {
    pub(crate) args: &'a TraceRayArgs,
    pub(crate) payload: *mut u8,
    pub(crate) tlas: &'a Tlas,
    pub(crate) ray: RayInput,
    pub(crate) committed: Option<HitInfo>,
    pub(crate) tmax: f32,
    pub(crate) ended: bool,
    /// The procedural candidate whose intersection shader is running.
    pub(crate) candidate: Option<HitInfo>,
    /// Its opacity and any-hit shader.
    pub(crate) opaque: bool,
    pub(crate) any_hit: Option<&'a EntryPoint>,
    pub(crate) depth: u32,
}

/// How deep CallShader may nest (it is not bounded by the recursion limit, but the native stack
/// is; DXR says overflowing the pipeline stack removes the device).
pub(crate) const MAX_CALLABLE_DEPTH: u32 = 64;

host_fns! {
    fn host_trace_ray(ctx, inv, args: *const TraceRayArgs, payload: *mut u8)
        for TraceRay if TraceRay
    {
        // SAFETY: generated code passes its ctx and a TraceRayArgs it wrote on its stack.
        let args = unsafe { &*args };
        trace_ray(ctx, inv, args, payload)
    }
}

use dxr_scene::instance_flags::{
    CULL_DISABLE as INSTANCE_CULL_DISABLE, FORCE_NON_OPAQUE as INSTANCE_FORCE_NON_OPAQUE,
    FORCE_OPAQUE as INSTANCE_FORCE_OPAQUE, FRONT_CCW as INSTANCE_FRONT_CCW,
};

/// A candidate that the ray's flags do not cull: its opacity and, for a triangle, whether it
/// faces the ray once the instance flags are applied (false for procedural primitives).
pub(crate) struct Survivor {
    pub opaque: bool,
    pub front: bool,
}

/// Opacity and culling shared by TraceRay and RayQuery (fact sheet §5.6, §5.7); `facing` is a
/// triangle's object-space front-face test, `None` for a procedural primitive.
pub(crate) fn cull(
    inst: &dxr_scene::Instance,
    geometry_opaque: bool,
    facing: Option<bool>,
    flags: u32,
) -> Option<Survivor> {
    let opaque = is_opaque(geometry_opaque, inst.flags, flags);
    if (opaque && flags & ray_flags::CULL_OPAQUE != 0)
        || (!opaque && flags & ray_flags::CULL_NON_OPAQUE != 0)
    {
        return None;
    }
    let front = facing.is_some_and(|f| front_facing(inst, f));
    if facing.is_some()
        && inst.flags & INSTANCE_CULL_DISABLE == 0
        && ((!front && flags & ray_flags::CULL_BACK_FACING_TRIANGLES != 0)
            || (front && flags & ray_flags::CULL_FRONT_FACING_TRIANGLES != 0))
    {
        return None;
    }
    Some(Survivor { opaque, front })
}

/// Opacity in the order of fact sheet §5.6: geometry, then instance, then ray flags.
pub(crate) fn is_opaque(geometry_opaque: bool, instance_flags: u32, ray: u32) -> bool {
    let mut opaque = geometry_opaque;
    // [policy] FORCE_OPAQUE wins over FORCE_NON_OPAQUE on one instance (as AMD's GPURT).
    if instance_flags & INSTANCE_FORCE_OPAQUE != 0 {
        opaque = true;
    } else if instance_flags & INSTANCE_FORCE_NON_OPAQUE != 0 {
        opaque = false;
    }
    if ray & ray_flags::FORCE_OPAQUE != 0 {
        opaque = true;
    } else if ray & ray_flags::FORCE_NON_OPAQUE != 0 {
        opaque = false;
    }
    opaque
}

/// The state a triangle candidate's opacity micromap gives it (DXR 1.2), after
/// `FORCE_OMM_2_STATE` (ray or instance) folds the unknown states into the known ones; `None`
/// when no micromap applies (none linked, or the instance has `DISABLE_OMMS`). Opaque then
/// stands for the geometry's `OPAQUE` flag, unknown for its absence; transparent drops the
/// candidate before any flag is applied.
pub(crate) fn omm_state(
    geom: &dxr_scene::BlasGeometry,
    inst: &dxr_scene::Instance,
    flags: u32,
    primitive: u32,
    barycentrics: [f32; 2],
) -> Option<u8> {
    use dxr_scene::omm_state as s;
    let omm = geom.omm.as_ref()?;
    if inst.flags & dxr_scene::instance_flags::DISABLE_OMMS != 0 {
        return None;
    }
    let two_state = flags & ray_flags::FORCE_OMM_2_STATE != 0
        || inst.flags & dxr_scene::instance_flags::FORCE_OMM_2_STATE != 0;
    Some(match omm.state(primitive, barycentrics) {
        s::UNKNOWN_TRANSPARENT if two_state => s::TRANSPARENT,
        s::UNKNOWN_OPAQUE if two_state => s::OPAQUE,
        state => state,
    })
}

/// The words a micromap state is named by in trace lines.
pub(crate) fn omm_state_name(state: u8) -> &'static str {
    match state {
        dxr_scene::omm_state::TRANSPARENT => "transparent",
        dxr_scene::omm_state::OPAQUE => "opaque",
        dxr_scene::omm_state::UNKNOWN_TRANSPARENT => "unknown-transparent",
        _ => "unknown-opaque",
    }
}

/// Runs one shader for the TraceRay (or CallShader) of `ctx`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn invoke<'a>(
    inv: &Inv<'a>,
    entry: &'a EntryPoint,
    stage: Stage,
    depth: u32,
    ray: Option<&RayState>,
    hit: Option<&HitInfo>,
    tlas: Option<&'a Tlas>,
    trace: *mut TraceState<'a>,
    payload: *mut u8,
    callable_depth: u32,
    record: u32,
) -> u32 {
    // Shaders see their record's local constant buffers over the global bindings: hit-group
    // shaders by the hit's group, miss and callable shaders by `record`, their table index.
    let table = match (stage, hit) {
        (Stage::AnyHit | Stage::ClosestHit | Stage::Intersection, Some(h)) => {
            Some((inv.shared.record_descs, h.hit_group))
        }
        (Stage::Miss, _) => Some((inv.shared.miss_descs, record)),
        (Stage::Callable, _) => Some((inv.shared.callable_descs, record)),
        _ => None,
    };
    let resources = table
        .and_then(|(t, i)| t.get(i as usize))
        .and_then(|d| d.as_ref())
        .map_or(inv.shared.descs, |d| d[1..].as_ptr());
    // The shaders a packet lane's rays run trace in packets too (on the lane's stack); no other
    // link reaches them (barriers and waves belong to the launch entry).
    // SAFETY: `group` is null or points at the link of the coroutine running this thread.
    let group = match unsafe { inv.group.as_ref() } {
        Some(l) if l.packet.is_some() => inv.group,
        _ => std::ptr::null(),
    };
    let child = Inv {
        group,
        shared: inv.shared,
        thread: inv.thread,
        index: inv.index,
        ray: ray.map_or(std::ptr::null(), |r| r as *const RayState),
        hit: hit.map_or(std::ptr::null(), |h| h as *const HitInfo),
        tlas,
        trace,
        shader: &entry.name,
        callable_depth,
        budget: inv.budget,
    };
    let mut cctx = InvocationCtx {
        host: &HOST,
        resources,
        runtime: &child as *const Inv as *mut c_void,
        stage: stage as u32,
        depth,
        statics: std::ptr::null_mut(),
        groupshared: std::ptr::null_mut(),
        loop_budget: inv.budget,
        dispatch_index: [0; 4],
        dispatch_dims: [
            inv.shared.dims[0],
            inv.shared.dims[1],
            inv.shared.dims[2],
            0,
        ],
        ray: [0; 8],
        hit: [0; 8],
    };
    cctx.set_dispatch_index(inv.index);
    // The system values generated code reads from the context (`dxr_abi::ctx_system_value`),
    // written in place.
    if let Some(r) = ray {
        let t_current = match (stage, hit) {
            (Stage::AnyHit | Stage::ClosestHit, Some(h)) => h.t,
            _ => r.ray.tmax,
        };
        let (o, d) = (r.ray.origin, r.ray.direction);
        cctx.ray = [o[0], o[1], o[2], r.ray.tmin, d[0], d[1], d[2], t_current].map(f32::to_bits);
        cctx.hit[0] = r.flags;
    }
    let no_attrs = [0u32; 8];
    let mut attrs = no_attrs.as_ptr() as *const u8;
    if let Some(h) = hit {
        let id = tlas
            .and_then(|t| t.instances.get(h.instance as usize))
            .map_or(0, |i| i.desc.id & 0xFF_FFFF);
        // Word by word: the hit was just written field by field, and a load of two of its
        // fields as one word (what the copy became) is not forwarded from their two stores.
        // SAFETY: a read of a field through a live reference.
        let word = |w: &u32| unsafe { std::ptr::read_volatile(w) };
        cctx.hit[1..6].copy_from_slice(&[
            word(&h.instance),
            id,
            word(&h.geometry),
            word(&h.primitive),
            word(&h.kind),
        ]);
        attrs = h.attrs.as_ptr() as *const u8;
    }
    // SAFETY: `entry.func` has the EntryFn ABI; payload and attributes outlive the call.
    unsafe { (entry.func)(&mut cctx, payload, attrs) }
}

/// Fails when a TraceRay's (or CallShader's) payload is not the type `entry` takes. Inlined:
/// it runs for every shader a ray invokes, and only the error is worth a call.
#[inline]
pub(crate) fn check_payload(
    inv: &Inv,
    entry: &EntryPoint,
    stage: Stage,
    size: u32,
    type_id: u32,
    caller: Intrinsic,
) -> Result<(), u32> {
    match &entry.payload {
        Some(p) if p.type_id != type_id || p.size != size => {
            Err(payload_mismatch(inv, entry, stage, size, caller))
        }
        _ => Ok(()),
    }
}

#[cold]
#[inline(never)]
fn payload_mismatch(
    inv: &Inv,
    entry: &EntryPoint,
    stage: Stage,
    size: u32,
    caller: Intrinsic,
) -> u32 {
    let p = entry.payload.as_ref().expect("a payload type");
    inv.fail(format!(
        "{} passes a {size}-byte {}, but {stage} shader `{}` takes `{}` ({} bytes): the types must match",
        caller.name(),
        if caller == Intrinsic::CallShader { "parameter" } else { "payload" },
        entry.name,
        p.name,
        p.size
    ))
}

/// What an any-hit shader decided.
pub(crate) enum AnyHit {
    Accept,
    Ignore,
    AcceptAndEnd,
    Fault(u32),
}

impl AnyHit {
    pub(crate) fn describe(&self) -> &'static str {
        match self {
            AnyHit::Accept => "accepted",
            AnyHit::Ignore => "IgnoreHit",
            AnyHit::AcceptAndEnd => "AcceptHitAndEndSearch",
            AnyHit::Fault(_) => "faulted",
        }
    }
}

/// Runs the any-hit shader on `hit`; its decision goes to the trace at `indent`.
pub(crate) fn run_any_hit<'a>(
    inv: &Inv<'a>,
    st: &TraceState<'a>,
    ah: &'a EntryPoint,
    hit: HitInfo,
    indent: u32,
) -> AnyHit {
    if inv.shared.heatmap {
        if let Some(h) = inv.thread.borrow_mut().heat.as_mut() {
            h.any_hit += 1;
        }
    }
    let r = any_hit_decision(inv, st, ah, hit);
    if inv.traced() {
        inv.trace_line(indent, format!("any-hit `{}`: {}", ah.name, r.describe()));
    }
    r
}

pub(crate) fn any_hit_decision<'a>(
    inv: &Inv<'a>,
    st: &TraceState<'a>,
    ah: &'a EntryPoint,
    hit: HitInfo,
) -> AnyHit {
    if let Err(s) = check_payload(
        inv,
        ah,
        Stage::AnyHit,
        st.args.payload_size,
        st.args.payload_type,
        Intrinsic::TraceRay,
    ) {
        return AnyHit::Fault(s);
    }
    let ray = RayState {
        ray: st.ray,
        flags: st.args.ray_flags,
    };
    match invoke(
        inv,
        ah,
        Stage::AnyHit,
        st.depth,
        Some(&ray),
        Some(&hit),
        inv.tlas,
        std::ptr::null_mut(),
        st.payload,
        inv.callable_depth,
        hit.hit_group,
    ) {
        0 => AnyHit::Accept,
        s if s == Fault::IgnoreHit as u32 => AnyHit::Ignore,
        s if s == Fault::AcceptHitAndEndSearch as u32 => AnyHit::AcceptAndEnd,
        s => AnyHit::Fault(s),
    }
}

/// Commits a hit: it becomes the closest, and ACCEPT_FIRST_HIT_AND_END_SEARCH ends the search.
pub(crate) fn commit(st: &mut TraceState, hit: HitInfo) -> Decision {
    st.committed = Some(hit);
    st.tmax = hit.t;
    if st.args.ray_flags & ray_flags::ACCEPT_FIRST_HIT_AND_END_SEARCH != 0 {
        st.ended = true;
        return Decision::End;
    }
    Decision::Commit(hit.t)
}

/// Whether every candidate a TraceRay with `args` can meet in a structure like `summary` is an
/// opaque triangle that no flag culls, whose hit group index is in the table: then every
/// candidate commits without a shader, and [`Tlas::nearest_triangle`] finds what the general
/// visitor would commit (fact sheet §5.6, §5.7; `spec/pipeline.md`, "Traversal paths").
fn opaque_triangles_only(
    pipeline: &crate::Pipeline,
    summary: dxr_scene::TlasSummary,
    args: &TraceRayArgs,
    flags: u32,
) -> bool {
    use ray_flags::*;
    let culls = CULL_BACK_FACING_TRIANGLES
        | CULL_FRONT_FACING_TRIANGLES
        | CULL_OPAQUE
        | CULL_NON_OPAQUE
        | SKIP_TRIANGLES;
    if flags & culls != 0
        || (summary.has_boxes && flags & SKIP_PROCEDURAL_PRIMITIVES == 0)
        || summary.has_omm
    {
        return false;
    }
    // A non-opaque triangle commits without a shader too when no hit group has an any-hit one.
    let opaque = flags & FORCE_OPAQUE != 0
        || (summary.opaque && flags & FORCE_NON_OPAQUE == 0)
        || !pipeline.any_hit;
    // The largest index the hit-group formula (§4) reaches over the structure.
    let reach = (args.ray_contribution & 0xF) as u64
        + (args.geometry_multiplier & 0xF) as u64 * summary.max_geometries.saturating_sub(1) as u64
        + summary.max_contribution as u64;
    opaque && (summary.max_geometries == 0 || reach < pipeline.hit_groups.len() as u64)
}

/// TraceRay's ray as the scene's ray, in place: the two types are laid out alike (checked
/// below), so that copies of it move whole halves, as generated code stores them (a copy
/// field by field, read back in halves, waited for its stores to reach the cache).
#[inline(always)]
fn ray_input(ray: &dxr_abi::RayDesc) -> &RayInput {
    use std::mem::{align_of, offset_of, size_of};
    const _: () = assert!(
        size_of::<dxr_abi::RayDesc>() == size_of::<RayInput>()
            && align_of::<dxr_abi::RayDesc>() == align_of::<RayInput>()
            && offset_of!(dxr_abi::RayDesc, origin) == offset_of!(RayInput, origin)
            && offset_of!(dxr_abi::RayDesc, tmin) == offset_of!(RayInput, tmin)
            && offset_of!(dxr_abi::RayDesc, direction) == offset_of!(RayInput, direction)
            && offset_of!(dxr_abi::RayDesc, tmax) == offset_of!(RayInput, tmax)
    );
    // SAFETY: both are `repr(C)` structs of the same f32 fields at the same offsets.
    unsafe { &*(ray as *const dxr_abi::RayDesc as *const RayInput) }
}

/// What a TraceRay's structure, walk flags and hit-group arguments decide, kept by the
/// thread from one TraceRay to the next ([`ThreadState::trace_memo`](crate::dispatch::ThreadState)).
#[derive(Clone, Copy, Debug)]
pub(crate) struct TraceMemo {
    /// Every candidate the ray can meet is an opaque triangle ([`opaque_triangles_only`]).
    pub(crate) opaque_only: bool,
    /// The walk flags are an invalid combination (counted for a warning).
    pub(crate) invalid_flags: bool,
}

/// TraceRay: the traversal, then the closest-hit or miss shader.
///
/// Inlined, with the plain instance, into `host_trace_ray` (and [`guard`] with it): a packet
/// lane resumes inside it, and every frame between it and the shader returns through a
/// return address the coroutine switch has taken out of the processor's return predictor,
/// each a mispredicted branch.
///
/// [`guard`]: crate::host::guard
#[inline(always)]
pub(crate) fn trace_ray(
    ctx: &InvocationCtx,
    inv: &Inv,
    args: &TraceRayArgs,
    payload: *mut u8,
) -> u32 {
    // Separate instances, so that the untraced one (every thread but one) carries no trace
    // code, and a dispatch without heatmaps no counting.
    if inv.traced() {
        trace_ray_apart::<true, true>(ctx, inv, args, payload)
    } else if inv.shared.heatmap {
        trace_ray_apart::<false, true>(ctx, inv, args, payload)
    } else {
        trace_ray_as::<false, false>(ctx, inv, args, payload)
    }
}

/// The traced and the counted instances, called: only their threads pay for the frame.
#[inline(never)]
fn trace_ray_apart<const TRACED: bool, const COUNTED: bool>(
    ctx: &InvocationCtx,
    inv: &Inv,
    args: &TraceRayArgs,
    payload: *mut u8,
) -> u32 {
    trace_ray_as::<TRACED, COUNTED>(ctx, inv, args, payload)
}

/// `COUNTED`: the walk's work and the depth go to the thread's heat when the dispatch counts
/// it (a second compiled walk); without, nothing is counted.
#[inline(always)]
pub(crate) fn trace_ray_as<const TRACED: bool, const COUNTED: bool>(
    ctx: &InvocationCtx,
    inv: &Inv,
    args: &TraceRayArgs,
    payload: *mut u8,
) -> u32 {
    match traverse_as::<TRACED, COUNTED>(ctx, inv, args, payload, Intrinsic::TraceRay) {
        Ok(t) => shade_as::<TRACED>(inv, args, payload, &t),
        Err(s) => s,
    }
}

/// What a TraceRay's traversal (with its any-hit and intersection shaders) committed, for
/// the closest-hit or miss shader that follows, or for a hit object.
pub(crate) struct Traversal<'a> {
    pub(crate) committed: Option<HitInfo>,
    pub(crate) tlas: Option<&'a Tlas>,
    pub(crate) ray: RayInput,
    /// The recursion level of the ray (1: traced by ray generation).
    pub(crate) depth: u32,
}

/// Fails when a TraceRay (or a hit object's TraceRay or Invoke) from `ctx` would exceed the
/// pipeline's recursion limit.
#[inline]
pub(crate) fn check_depth(ctx: &InvocationCtx, inv: &Inv, caller: Intrinsic) -> Result<(), u32> {
    if ctx.depth < inv.shared.pipeline.max_recursion_depth {
        return Ok(());
    }
    Err(depth_exceeded(ctx, inv, caller))
}

#[cold]
#[inline(never)]
fn depth_exceeded(ctx: &InvocationCtx, inv: &Inv, caller: Intrinsic) -> u32 {
    inv.fail(format!(
        "{} from {} shader `{}` at recursion depth {} exceeds the pipeline's MaxTraceRecursionDepth of {} (device removed)",
        caller.name(),
        stage_of(ctx),
        inv.shader,
        ctx.depth,
        inv.shared.pipeline.max_recursion_depth
    ))
}

/// The traversal of a TraceRay, as [`trace_ray`] picks its instance.
pub(crate) fn traverse<'a>(
    ctx: &InvocationCtx,
    inv: &Inv<'a>,
    args: &TraceRayArgs,
    payload: *mut u8,
    caller: Intrinsic,
) -> Result<Traversal<'a>, u32> {
    if inv.traced() {
        traverse_as::<true, true>(ctx, inv, args, payload, caller)
    } else if inv.shared.heatmap {
        traverse_as::<false, true>(ctx, inv, args, payload, caller)
    } else {
        traverse_as::<false, false>(ctx, inv, args, payload, caller)
    }
}

/// Runs the closest-hit or miss shader of a traversal, as [`trace_ray`] picks its instance.
pub(crate) fn shade<'a>(
    inv: &Inv<'a>,
    args: &TraceRayArgs,
    payload: *mut u8,
    t: &Traversal<'a>,
) -> u32 {
    if inv.traced() {
        shade_as::<true>(inv, args, payload, t)
    } else {
        shade_as::<false>(inv, args, payload, t)
    }
}

// Inlined into `trace_ray_as` (and the hit-object wrappers): a call here, passing the
// traversal's result by value, cost TraceRay 4% more instructions.
#[inline(always)]
fn traverse_as<'a, const TRACED: bool, const COUNTED: bool>(
    ctx: &InvocationCtx,
    inv: &Inv<'a>,
    args: &TraceRayArgs,
    payload: *mut u8,
    caller: Intrinsic,
) -> Result<Traversal<'a>, u32> {
    let shared = inv.shared;
    let pipeline = shared.pipeline;
    check_depth(ctx, inv, caller)?;
    let ray = *ray_input(&args.ray);
    let flags = args.ray_flags;
    // The pipeline's SKIP_TRIANGLES and SKIP_PROCEDURAL_PRIMITIVES join every TraceRay's
    // flags for the walk; RayFlags() shows the ray's own.
    let walk = flags
        | (pipeline.flags & (ray_flags::SKIP_TRIANGLES | ray_flags::SKIP_PROCEDURAL_PRIMITIVES));
    let accel = shared.bindings.accel(args.accel_slot);
    let valid = ray.is_valid();
    let traced = TRACED;
    let opaque_path;
    {
        let mut t = inv.thread.borrow_mut();
        // What a TraceRay's structure, flags and hit-group arguments allow is the same for
        // the whole dispatch: the thread keeps the last answer. The key holds the 4 bits of
        // each hit-group argument that the answer reads, packed (the words as generated code
        // stored them, compared as one 8-byte load, could not be forwarded from its stores).
        let key = [
            args.accel_slot,
            walk,
            (args.ray_contribution & 0xF) | (args.geometry_multiplier & 0xF) << 4,
        ];
        let memo = match t.trace_memo {
            Some((k, v)) if k == key => v,
            _ => {
                let v = TraceMemo {
                    opaque_only: accel.is_some_and(|a| {
                        opaque_triangles_only(pipeline, a.tlas.summary(), args, walk)
                    }),
                    invalid_flags: ray_flags::invalid_combination(walk).is_some(),
                };
                t.trace_memo = Some((key, v));
                v
            }
        };
        opaque_path = !traced && !shared.visitor_traversal && valid && memo.opaque_only;
        t.counts.rays += 1;
        t.counts.invalid_flags += memo.invalid_flags as u64;
        // [policy] NaN components or an invalid extent: a miss-only ray, counted for a warning.
        t.counts.invalid_rays += !valid as u64;
        t.counts.opaque_rays += opaque_path as u64;
        if COUNTED && shared.heatmap {
            if let Some(h) = t.heat.as_mut() {
                h.depth = h.depth.max(ctx.depth + 1);
            }
        }
    }
    let depth = ctx.depth + 1;
    let counted = COUNTED && shared.heatmap;
    let counter = dxr_scene::WalkCounter::default();
    if traced {
        let v = |v: [f32; 3]| format!("({}, {}, {})", v[0], v[1], v[2]);
        inv.trace_line(
            depth - 1,
            format!(
                "{} from {} `{}` (depth {depth}): origin {} direction {} t [{}, {}] flags {flags:#x} mask {:#04x} hit groups {} + {}×geometry + instance, miss {}",
                caller.name(),
                stage_of(ctx),
                inv.shader,
                v(ray.origin),
                v(ray.direction),
                ray.tmin,
                ray.tmax,
                args.instance_mask & 0xFF,
                args.ray_contribution & 0xF,
                args.geometry_multiplier & 0xF,
                args.miss_index & 0xFFFF
            ),
        );
        if !valid {
            inv.trace_line(depth, "invalid ray (NaN or bad extent): a miss".into());
        } else if accel.is_none() {
            inv.trace_line(depth, "no acceleration structure bound: a miss".into());
        }
    }
    let mut fault: Option<u32> = None;
    let mut committed = None;
    if opaque_path {
        let tlas = &accel.expect("checked above").tlas;
        let first = walk & ray_flags::ACCEPT_FIRST_HIT_AND_END_SEARCH != 0;
        // SAFETY: `group` is null or points at the link of the coroutine running this thread.
        // (Packet lanes never run with heatmaps, so a counted walk is never a packet's.)
        let packed = unsafe { inv.group.as_ref() }.and_then(|l| {
            let lane = l.packet?;
            crate::group::trace_in_packet(l, lane, tlas, ray, args.instance_mask, first)
        });
        let nearest = match packed {
            Some(hit) => hit,
            None if counted => {
                tlas.nearest_triangle_counted(&ray, args.instance_mask, first, &counter)
            }
            None => tlas.nearest_triangle(&ray, args.instance_mask, first),
        };
        committed = nearest.map(|h| {
            // As the visitor below commits it (the index is in range, no culling flag is set).
            let inst = &tlas.instances[h.instance as usize].desc;
            let hg = hit_group_index(args, h.geometry, inst);
            HitInfo::candidate(h.instance, h.geometry, h.hit.primitive, hg).triangle(
                h.hit.t,
                h.hit.barycentrics,
                front_facing(inst, h.hit.front_face),
            )
        });
    } else if let (Some(accel), true) = (accel, valid) {
        let tlas = &accel.tlas;
        let mut st = TraceState {
            args,
            payload,
            tlas,
            ray,
            committed: None,
            tmax: ray.tmax,
            ended: false,
            candidate: None,
            opaque: true,
            any_hit: None,
            depth,
        };
        let st_ptr: *mut TraceState = &mut st;
        let inv_t = Inv {
            group: std::ptr::null(),
            shared: inv.shared,
            thread: inv.thread,
            index: inv.index,
            ray: inv.ray,
            hit: inv.hit,
            tlas: Some(tlas),
            trace: std::ptr::null_mut(),
            shader: inv.shader,
            callable_depth: inv.callable_depth,
            budget: inv.budget,
        };
        let skip_tri = walk & ray_flags::SKIP_TRIANGLES != 0;
        let skip_box = walk & ray_flags::SKIP_PROCEDURAL_PRIMITIVES != 0;
        let mut visit = |c: &dxr_scene::Candidate, _oray: &RayInput| {
            if fault.is_some() {
                return Decision::End;
            }
            let inst = &tlas.instances[c.instance as usize].desc;
            let Some(blas) = &inst.blas else {
                return Decision::Ignore;
            };
            let geom = &blas.geometries[c.geometry as usize];
            let hg = hit_group_index(args, c.geometry, inst);
            let Some(group) = pipeline.hit_groups.get(hg as usize) else {
                fault = Some(inv.fail(format!(
                    "hit group index {hg} is outside the hit group table ({} records)",
                    pipeline.hit_groups.len()
                )));
                return Decision::End;
            };
            // An opacity micromap decides a triangle's opacity in place of its geometry flag.
            let mut geometry_opaque = geom.opaque;
            if let Some((_, bary, _)) = c.triangle {
                if let Some(state) = omm_state(geom, inst, walk, c.primitive, bary) {
                    if pipeline.flags & crate::pipeline_flags::ALLOW_OPACITY_MICROMAPS == 0 {
                        fault = Some(inv.fail(format!(
                            "a ray met an opacity micromap (instance {} geometry {} primitive {}), but the pipeline does not allow them: set its flag ALLOW_OPACITY_MICROMAPS (run file: [pipeline] flags = [\"allow_opacity_micromaps\"])",
                            c.instance, c.geometry, c.primitive
                        )));
                        return Decision::End;
                    }
                    use dxr_scene::omm_state as s;
                    let known = matches!(state, s::TRANSPARENT | s::OPAQUE);
                    if known {
                        // Without the micromap, a non-opaque triangle would have run its
                        // any-hit shader (when the flags leave it non-opaque).
                        let would_run = !is_opaque(geom.opaque, inst.flags, walk)
                            && group.as_ref().is_some_and(|g| g.any_hit.is_some());
                        let runs = state == s::OPAQUE && !is_opaque(true, inst.flags, walk);
                        let mut t = inv.thread.borrow_mut();
                        t.counts.omm_resolved += 1;
                        t.counts.any_hit_saved += (would_run && !runs) as u64;
                    }
                    if traced {
                        inv.trace_line(
                            depth,
                            format!(
                                "opacity micromap: primitive {} at ({}, {}) is {}",
                                c.primitive,
                                bary[0],
                                bary[1],
                                omm_state_name(state)
                            ),
                        );
                    }
                    if state == s::TRANSPARENT {
                        return Decision::Ignore;
                    }
                    geometry_opaque = state == s::OPAQUE;
                }
            }
            let survivor = cull(inst, geometry_opaque, c.triangle.map(|t| t.2), walk);
            if traced {
                let what = match c.triangle {
                    Some((t, bary, _)) => {
                        format!("triangle t={t} barycentrics ({}, {})", bary[0], bary[1])
                    }
                    None => "procedural box".into(),
                };
                let fate = match &survivor {
                    None => "culled by the flags".to_string(),
                    Some(s) => format!(
                        "{}{}, hit group {hg}",
                        if c.triangle.is_some() {
                            if s.front {
                                "front-facing, "
                            } else {
                                "back-facing, "
                            }
                        } else {
                            ""
                        },
                        if s.opaque { "opaque" } else { "non-opaque" }
                    ),
                };
                inv.trace_line(
                    depth,
                    format!(
                        "candidate: instance {} geometry {} primitive {}: {what}: {fate}",
                        c.instance, c.geometry, c.primitive
                    ),
                );
            }
            let Some(Survivor { opaque, front }) = survivor else {
                return Decision::Ignore;
            };
            let mut hit = HitInfo::candidate(c.instance, c.geometry, c.primitive, hg);
            match c.triangle {
                Some((t, bary, _)) => {
                    let hit = hit.triangle(t, bary, front);
                    // A null hit group acts as opaque with no shaders.
                    let ah = group.as_ref().and_then(|g| g.any_hit.as_ref());
                    // SAFETY: `st_ptr` points at `st`, alive for the whole traversal.
                    let st = unsafe { &mut *st_ptr };
                    match ah {
                        Some(ah) if !opaque => match run_any_hit(&inv_t, st, ah, hit, depth + 1) {
                            AnyHit::Accept => commit(st, hit),
                            AnyHit::Ignore => Decision::Ignore,
                            AnyHit::AcceptAndEnd => {
                                commit(st, hit);
                                st.ended = true;
                                Decision::End
                            }
                            AnyHit::Fault(s) => {
                                fault = Some(s);
                                Decision::End
                            }
                        },
                        _ => {
                            if traced {
                                inv.trace_line(depth + 1, "committed".into());
                            }
                            commit(st, hit)
                        }
                    }
                }
                None => {
                    // A procedural primitive: its intersection shader decides (a null hit group
                    // has none, so the box can never be hit).
                    let Some(is) = group.as_ref().and_then(|g| g.intersection.as_ref()) else {
                        if traced {
                            inv.trace_line(depth + 1, "no intersection shader: never hit".into());
                        }
                        return Decision::Ignore;
                    };
                    if traced {
                        inv.trace_line(depth + 1, format!("intersection `{}`", is.name));
                    }
                    let before = {
                        // SAFETY: as above; the reference ends before the shader runs.
                        let st = unsafe { &mut *st_ptr };
                        st.candidate = Some(hit);
                        st.opaque = opaque;
                        st.any_hit = group.as_ref().and_then(|g| g.any_hit.as_ref());
                        hit.t = st.tmax;
                        st.committed.map(|h| h.t)
                    };
                    let r = RayState { ray, flags };
                    let status = invoke(
                        &inv_t,
                        is,
                        Stage::Intersection,
                        depth,
                        Some(&r),
                        Some(&hit),
                        inv_t.tlas,
                        st_ptr,
                        std::ptr::null_mut(),
                        inv.callable_depth,
                        hit.hit_group,
                    );
                    // SAFETY: the shader has returned; nothing else refers to `st`.
                    let st = unsafe { &mut *st_ptr };
                    st.candidate = None;
                    if status != 0 && status != Fault::EndSearch as u32 {
                        fault = Some(status);
                        return Decision::End;
                    }
                    if st.ended {
                        return Decision::End;
                    }
                    match st.committed {
                        Some(h) if Some(h.t) != before || before.is_none() => Decision::Commit(h.t),
                        _ => Decision::Ignore,
                    }
                }
            }
        };
        if counted {
            tlas.traverse_counted(
                &ray,
                args.instance_mask,
                skip_tri,
                skip_box,
                &counter,
                &mut visit,
            );
        } else {
            tlas.traverse(&ray, args.instance_mask, skip_tri, skip_box, &mut visit);
        }
        if let Some(f) = fault {
            return Err(f);
        }
        committed = st.committed;
    }
    if counted {
        if let Some(h) = inv.thread.borrow_mut().heat.as_mut() {
            h.add_walk(&counter);
        }
    }
    if traced {
        inv.thread.borrow_mut().ray_tree.push(crate::RaySegment {
            depth,
            origin: ray.origin,
            direction: ray.direction,
            tmin: ray.tmin,
            tend: committed.map_or(ray.tmax, |h| h.t),
            hit: committed.is_some(),
            flags,
        });
    }
    Ok(Traversal {
        committed,
        tlas: accel.map(|a| &a.tlas),
        ray,
        depth,
    })
}

/// The closest-hit shader of the committed hit (unless SKIP_CLOSEST_HIT_SHADER), or the
/// miss shader, on the payload.
#[inline(always)]
fn shade_as<'a, const TRACED: bool>(
    inv: &Inv<'a>,
    args: &TraceRayArgs,
    payload: *mut u8,
    t: &Traversal<'a>,
) -> u32 {
    let traced = TRACED;
    let pipeline = inv.shared.pipeline;
    let (committed, ray, depth, flags) = (t.committed, t.ray, t.depth, args.ray_flags);
    let state = RayState { ray, flags };
    let (entry, stage, record) = match committed {
        Some(h) => {
            if traced {
                inv.trace_line(
                    depth,
                    format!(
                        "closest hit: instance {} geometry {} primitive {} t={} hit kind {} hit group {}",
                        h.instance, h.geometry, h.primitive, h.t, h.kind, h.hit_group
                    ),
                );
            }
            if flags & ray_flags::SKIP_CLOSEST_HIT_SHADER != 0 {
                if traced {
                    inv.trace_line(
                        depth,
                        "SKIP_CLOSEST_HIT_SHADER: no closest-hit shader runs".into(),
                    );
                }
                return 0;
            }
            let ch = pipeline
                .hit_groups
                .get(h.hit_group as usize)
                .and_then(|g| g.as_ref())
                .and_then(|g| g.closest_hit.as_ref());
            (ch, Stage::ClosestHit, h.hit_group)
        }
        None => {
            let index = (args.miss_index & 0xFFFF) as usize;
            let Some(miss) = pipeline.miss.get(index) else {
                return inv.fail(format!(
                    "miss shader index {index} is outside the miss shader table ({} records)",
                    pipeline.miss.len()
                ));
            };
            (miss.as_ref().map(|r| &r.entry), Stage::Miss, index as u32)
        }
    };
    let Some(entry) = entry else {
        if traced {
            inv.trace_line(
                depth,
                format!("{stage} record {record} is null: no shader runs"),
            );
        }
        return 0; // a null record: no shader runs
    };
    if traced {
        inv.trace_line(depth, format!("{stage} `{}` (record {record})", entry.name));
    }
    if let Err(s) = check_payload(
        inv,
        entry,
        stage,
        args.payload_size,
        args.payload_type,
        Intrinsic::TraceRay,
    ) {
        return s;
    }
    // The shader sees the structure the ray was traced through.
    let status = invoke(
        inv,
        entry,
        stage,
        depth,
        Some(&state),
        committed.as_ref(),
        t.tlas,
        std::ptr::null_mut(),
        payload,
        inv.callable_depth,
        record,
    );
    if traced && status == 0 {
        // SAFETY: the payload is the caller's `payload_size`-byte struct.
        let words = unsafe {
            std::slice::from_raw_parts(payload as *const u32, args.payload_size as usize / 4)
        };
        inv.trace_line(
            depth,
            format!("payload after {stage}: {}", describe_words(words)),
        );
    }
    status
}

/// Payload words for the trace (it does not know the struct's fields): each in hex, after the
/// float it is when its exponent is a normal float's, else the integer; at most 16.
pub(crate) fn describe_words(words: &[u32]) -> String {
    let mut s: Vec<String> = words
        .iter()
        .take(16)
        .map(|&w| {
            let exponent = (w >> 23) & 0xFF;
            if (1..255).contains(&exponent) {
                format!("{} ({w:#010x})", f32::from_bits(w))
            } else {
                format!("{w} ({w:#010x})")
            }
        })
        .collect();
    if words.len() > 16 {
        s.push(format!("… {} more words", words.len() - 16));
    }
    s.join(", ")
}

host_fns! {
    fn host_report_hit(ctx, inv, t: f32, kind: u32, attrs: *const u8, attr_size: u32, accepted: *mut u32)
        for ReportHit if ReportHit
    {
        // SAFETY: generated code passes its ctx, an attribute struct of `attr_size` bytes and a
        // result word.
        unsafe { *accepted = 0 };
        if inv.trace.is_null() {
            return inv.fail("ReportHit outside of a TraceRay".into());
        }
        // SAFETY: set by the TraceRay that runs this intersection shader.
        let st = unsafe { &mut *inv.trace };
        let Some(mut hit) = st.candidate else {
            return inv.fail("ReportHit without a procedural candidate".into());
        };
        if kind > 127 {
            return inv.fail(format!(
                "ReportHit with hit kind {kind}: user hit kinds are 0 to 127"
            ));
        }
        // Procedural extents are inclusive (§5.5); out-of-range hits are rejected before any-hit.
        let traced = inv.traced();
        if t < st.ray.tmin || t > st.tmax || t.is_nan() {
            if traced {
                inv.trace_line(st.depth + 1, format!("ReportHit(t={t}, kind {kind}): outside [{}, {}], rejected", st.ray.tmin, st.tmax));
            }
            return 0;
        }
        if traced {
            inv.trace_line(st.depth + 1, format!("ReportHit(t={t}, kind {kind})"));
        }
        // The hit group's shaders must take the struct the intersection shader reports.
        let group = inv.shared.pipeline.hit_groups.get(hit.hit_group as usize);
        let taker = group.and_then(|g| g.as_ref()).and_then(|g| {
            [&g.closest_hit, &g.any_hit]
                .into_iter()
                .flatten()
                .find_map(|e| e.attributes.as_ref().map(|a| (e, a)))
        });
        if let Some((e, a)) = taker {
            if a.size != attr_size {
                return inv.fail(format!(
                    "intersection shader `{}` reports {attr_size}-byte attributes, but {} shader `{}` takes `{}` ({} bytes)",
                    inv.shader, e.stage, e.name, a.name, a.size
                ));
            }
        }
        hit.t = t;
        hit.kind = kind;
        let n = (attr_size as usize).min(32) / 4;
        let src = unsafe { std::slice::from_raw_parts(attrs as *const u32, n) };
        hit.attrs = [0; 8];
        hit.attrs[..n].copy_from_slice(src);
        hit.attr_size = (n * 4) as u32;
        let inv_t = Inv {
            group: std::ptr::null(),
                shared: inv.shared,
            thread: inv.thread,
            index: inv.index,
            ray: inv.ray,
            hit: inv.hit,
            tlas: Some(st.tlas),
            trace: std::ptr::null_mut(),
            shader: inv.shader,
            callable_depth: inv.callable_depth,
            budget: inv.budget,
        };
        let decision = match st.any_hit {
            Some(ah) if !st.opaque => match run_any_hit(&inv_t, st, ah, hit, st.depth + 2) {
                AnyHit::Accept => commit(st, hit),
                AnyHit::Ignore => return 0,
                AnyHit::AcceptAndEnd => {
                    commit(st, hit);
                    st.ended = true;
                    Decision::End
                }
                AnyHit::Fault(s) => return s,
            },
            _ => commit(st, hit),
        };
        unsafe { *accepted = 1 };
        if matches!(decision, Decision::End) {
            // The search is over: end the intersection shader too (ReportHit never returns).
            return Fault::EndSearch as u32;
        }
        0
    }
}

host_fns! {
    fn host_call_shader(ctx, inv, index: u32, param: *mut u8, size: u32, type_id: u32)
        for CallShader if CallShader
    {
        // SAFETY: generated code passes its ctx and its parameter struct.
        let pipeline = inv.shared.pipeline;
        let Some(slot) = pipeline.callables.get(index as usize) else {
            return inv.fail(format!(
                "callable shader index {index} is outside the callable shader table ({} records)",
                pipeline.callables.len()
            ));
        };
        let Some(entry) = slot.as_ref().map(|r| &r.entry) else {
            return 0;
        };
        if inv.callable_depth >= MAX_CALLABLE_DEPTH {
            return inv.fail(format!(
                "CallShader nested more than {MAX_CALLABLE_DEPTH} deep (the pipeline stack would overflow: device removed)"
            ));
        }
        if let Err(s) = check_payload(inv, entry, Stage::Callable, size, type_id, Intrinsic::CallShader) {
            return s;
        }
        if inv.traced() {
            inv.trace_line(ctx.depth, format!("CallShader({index}) from `{}`: callable `{}`", inv.shader, entry.name));
        }
        // Callables do not count toward the TraceRay recursion depth.
        invoke(inv, entry, Stage::Callable, ctx.depth, inv.ray(), inv.hit(), inv.tlas, std::ptr::null_mut(), param, inv.callable_depth + 1, index)
    }
}
