//! DXR 1.1 inline ray tracing: the `RayQuery` state machine (fact sheet §8).
//!
//! `TraceRayInline` collects every candidate along the ray at once (traversal with a visitor
//! that never commits); `Proceed` then walks that list: opaque triangles commit themselves when
//! they are closer than the committed hit, non-opaque triangles and procedural primitives are
//! handed to the shader. No shader runs during traversal, so the state lives outside the JIT
//! stack, indexed by the handle the generated code holds; copies of a handle share one state.

use crate::host::Inv;
use crate::sysval::put_matrix;
use crate::trace::{cull, omm_state, Survivor};
use dxr_abi::{ray_flags, RayDesc, RayQueryOp};
use dxr_scene::RayInput;

/// Live queries per ray-generation thread; a shader that allocates more (a `RayQuery` declared in
/// an unbounded loop) is stopped with an error instead of exhausting memory.
const MAX_QUERIES: usize = 1 << 16;

#[derive(Clone, Copy, Debug)]
pub(crate) struct Hit {
    pub(crate) t: f32,
    pub(crate) instance: u32,
    pub(crate) geometry: u32,
    pub(crate) primitive: u32,
    /// `(barycentrics, front face)` for triangles.
    pub(crate) triangle: Option<([f32; 2], bool)>,
    opaque: bool,
}

/// What `dx::HitObject::FromRayQuery` reads of a query: its acceleration structure's slot,
/// its flags, its ray and its committed hit (`None`: nothing committed).
pub(crate) struct Committed {
    pub(crate) accel: u32,
    pub(crate) flags: u32,
    pub(crate) ray: RayInput,
    pub(crate) hit: Option<Hit>,
}

/// The committed state of query `handle` (see [`Committed`]).
pub(crate) fn committed(inv: &Inv, handle: u32) -> R<Committed> {
    let thread = inv.thread.borrow();
    let q = thread
        .queries
        .get(handle as usize)
        .ok_or_else(|| format!("RayQuery handle {handle} does not name a query"))?;
    let tr = q.traced.as_ref().ok_or_else(|| {
        "dx::HitObject::FromRayQuery on a RayQuery before its TraceRayInline() (DXR leaves this undefined)".to_string()
    })?;
    Ok(Committed {
        accel: tr.accel,
        flags: tr.flags,
        ray: tr.ray,
        hit: tr.committed,
    })
}

/// `RAYQUERY_FLAG_ALLOW_OPACITY_MICROMAPS`, of a query's second template argument.
const ALLOW_OPACITY_MICROMAPS: u32 = 0x1;

/// One query's state.
#[derive(Debug, Default)]
pub(crate) struct Query {
    template_flags: u32,
    /// The RAYQUERY_FLAGs (SM 6.9).
    query_flags: u32,
    traced: Option<Traced>,
}

#[derive(Debug)]
struct Traced {
    accel: u32,
    flags: u32,
    ray: RayInput,
    candidates: Vec<Hit>,
    next: usize,
    /// The candidate Proceed returned last, while it is current.
    candidate: Option<Hit>,
    committed: Option<Hit>,
    tmax: f32,
    done: bool,
}

/// Status of a method call that cannot proceed: the message for the error report.
type R<T> = Result<T, String>;

/// Runs method `op` (or allocates a query when `op == u32::MAX`), writing its result words.
pub(crate) fn call(
    inv: &Inv,
    depth: u32,
    handle: u32,
    op: u32,
    args: &[u32; 12],
    out: &mut [u32; 12],
) -> R<()> {
    let mut thread = inv.thread.borrow_mut();
    let queries = &mut thread.queries;
    if op == u32::MAX {
        if queries.len() >= MAX_QUERIES {
            return Err(format!(
                "more than {MAX_QUERIES} RayQuery objects were created by one ray-generation thread (is one declared inside an unbounded loop?)"
            ));
        }
        out[0] = queries.len() as u32;
        // The type's ray flags, with its RAYQUERY_FLAGs from bit 16.
        queries.push(Query {
            template_flags: args[0] & 0xFFFF,
            query_flags: args[0] >> 16,
            traced: None,
        });
        return Ok(());
    }
    let op = RayQueryOp::from_u32(op)
        .ok_or_else(|| format!("unknown RayQuery operation {op} (a compiler bug)"))?;
    let name = op.name();
    let q = queries
        .get_mut(handle as usize)
        .ok_or_else(|| format!("RayQuery handle {handle} does not name a query"))?;
    if op == RayQueryOp::TraceRayInline {
        drop(thread);
        return trace_ray_inline(inv, depth, handle, args);
    }
    let Some(tr) = q.traced.as_mut() else {
        return Err(format!(
            "RayQuery.{name}() was called before TraceRayInline() (DXR leaves this undefined)"
        ));
    };
    let f = |v: f32| v.to_bits();
    let put3 = |out: &mut [u32; 12], v: [f32; 3]| {
        for i in 0..3 {
            out[i] = v[i].to_bits();
        }
    };
    let shared = inv.shared;
    let tlas = shared.bindings.accel(tr.accel).map(|a| &a.tlas);
    use RayQueryOp as Op;
    match op {
        Op::TraceRayInline => unreachable!("handled above"),
        Op::Proceed => {
            let more = proceed(tr);
            out[0] = more as u32;
            if inv.traced() {
                let text = match (more, tr.candidate, tr.committed) {
                    (true, Some(h), _) => format!(
                        "RayQuery {handle}: Proceed() = true: candidate {}",
                        describe(&h, false)
                    ),
                    (_, _, Some(h)) => format!(
                        "RayQuery {handle}: Proceed() = false: committed {}",
                        describe(&h, true)
                    ),
                    _ => format!("RayQuery {handle}: Proceed() = false: nothing committed"),
                };
                thread.trace(shared.print_limit, depth, text);
            }
        }
        Op::Abort => {
            tr.done = true;
            tr.candidate = None;
            if inv.traced() {
                thread.trace(
                    shared.print_limit,
                    depth,
                    format!("RayQuery {handle}: Abort()"),
                );
            }
        }
        Op::CommitNonOpaqueTriangleHit => match tr.candidate {
            // The candidate already passed TMin < t < CommittedRayT; committing it again is a no-op.
            Some(h) if h.triangle.is_some() => {
                commit(tr, h);
                if inv.traced() {
                    let text = format!(
                        "RayQuery {handle}: CommitNonOpaqueTriangleHit() at t={}",
                        h.t
                    );
                    thread.trace(shared.print_limit, depth, text);
                }
            }
            _ => return Err(no_candidate(name, "a non-opaque triangle candidate")),
        },
        Op::CommitProceduralPrimitiveHit => match tr.candidate {
            Some(mut h) if h.triangle.is_none() => {
                // The shader guarantees TMin <= t <= CommittedRayT; the system does not check.
                h.t = f32::from_bits(args[0]);
                commit(tr, h);
                if inv.traced() {
                    let text = format!("RayQuery {handle}: CommitProceduralPrimitiveHit({})", h.t);
                    thread.trace(shared.print_limit, depth, text);
                }
            }
            _ => return Err(no_candidate(name, "a procedural primitive candidate")),
        },
        Op::CommittedStatus => {
            out[0] = match tr.committed {
                None => 0,
                Some(h) if h.triangle.is_some() => 1,
                Some(_) => 2,
            }
        }
        Op::RayFlags => out[0] = tr.flags,
        Op::WorldRayOrigin => put3(out, tr.ray.origin),
        Op::WorldRayDirection => put3(out, tr.ray.direction),
        Op::RayTMin => out[0] = f(tr.ray.tmin),
        Op::CommittedRayT => out[0] = f(tr.tmax),
        getter => {
            let (candidate, what) = hit_getter(getter);
            let hit = if candidate {
                let Some(h) = tr.candidate else {
                    return Err(no_candidate(name, "a candidate"));
                };
                h
            } else {
                let Some(h) = tr.committed else {
                    return Err(format!(
                        "RayQuery.{name}() was called while CommittedStatus() is COMMITTED_NOTHING (DXR leaves this undefined)"
                    ));
                };
                h
            };
            let instance = || {
                tlas.and_then(|t| t.instances.get(hit.instance as usize))
                    .ok_or_else(|| "the query's acceleration structure is gone".to_string())
            };

            let triangle = || {
                hit.triangle
                    .ok_or_else(|| format!("RayQuery.{name}() is only defined for a triangle hit"))
            };
            match what {
                G::Type => out[0] = hit.triangle.is_none() as u32,
                G::ProceduralNonOpaque => out[0] = !hit.opaque as u32,
                G::TriangleRayT => {
                    triangle()?;
                    out[0] = f(hit.t)
                }
                G::InstanceIndex => out[0] = hit.instance,
                G::InstanceId => out[0] = instance()?.desc.id & 0xFF_FFFF,
                G::InstanceContribution => out[0] = instance()?.desc.contribution & 0xFF_FFFF,
                G::GeometryIndex => out[0] = hit.geometry,
                G::PrimitiveIndex => out[0] = hit.primitive,
                G::ObjectRayOrigin | G::ObjectRayDirection => {
                    let Some(tlas) = tlas else {
                        return Err("the query's acceleration structure is gone".into());
                    };
                    let o = tlas.object_ray(hit.instance, &tr.ray);
                    put3(
                        out,
                        if what == G::ObjectRayOrigin {
                            o.origin
                        } else {
                            o.direction
                        },
                    );
                }
                G::ObjectToWorld3x4 => put_matrix(out, &instance()?.desc.transform, false),
                G::ObjectToWorld4x3 => put_matrix(out, &instance()?.desc.transform, true),
                G::WorldToObject3x4 => put_matrix(out, &instance()?.world_to_object, false),
                G::WorldToObject4x3 => put_matrix(out, &instance()?.world_to_object, true),
                G::Barycentrics => {
                    let (b, _) = triangle()?;
                    out[0] = f(b[0]);
                    out[1] = f(b[1]);
                }
                G::FrontFace => out[0] = triangle()?.1 as u32,
            }
        }
    }
    Ok(())
}

/// What a `Candidate*`/`Committed*` getter reads of its hit.
#[derive(Clone, Copy, PartialEq, Eq)]
enum G {
    Type,
    ProceduralNonOpaque,
    TriangleRayT,
    InstanceIndex,
    InstanceId,
    InstanceContribution,
    GeometryIndex,
    PrimitiveIndex,
    ObjectRayOrigin,
    ObjectRayDirection,
    ObjectToWorld3x4,
    ObjectToWorld4x3,
    WorldToObject3x4,
    WorldToObject4x3,
    Barycentrics,
    FrontFace,
}

/// A hit getter: whether it reads the candidate (else the committed hit), and what.
fn hit_getter(op: RayQueryOp) -> (bool, G) {
    use RayQueryOp as Op;
    match op {
        Op::CandidateType => (true, G::Type),
        Op::CandidateProceduralPrimitiveNonOpaque => (true, G::ProceduralNonOpaque),
        Op::CandidateTriangleRayT => (true, G::TriangleRayT),
        Op::CandidateInstanceIndex => (true, G::InstanceIndex),
        Op::CandidateInstanceID => (true, G::InstanceId),
        Op::CandidateInstanceContributionToHitGroupIndex => (true, G::InstanceContribution),
        Op::CandidateGeometryIndex => (true, G::GeometryIndex),
        Op::CandidatePrimitiveIndex => (true, G::PrimitiveIndex),
        Op::CandidateObjectRayOrigin => (true, G::ObjectRayOrigin),
        Op::CandidateObjectRayDirection => (true, G::ObjectRayDirection),
        Op::CandidateObjectToWorld3x4 => (true, G::ObjectToWorld3x4),
        Op::CandidateObjectToWorld4x3 => (true, G::ObjectToWorld4x3),
        Op::CandidateWorldToObject3x4 => (true, G::WorldToObject3x4),
        Op::CandidateWorldToObject4x3 => (true, G::WorldToObject4x3),
        Op::CandidateTriangleBarycentrics => (true, G::Barycentrics),
        Op::CandidateTriangleFrontFace => (true, G::FrontFace),
        Op::CommittedInstanceIndex => (false, G::InstanceIndex),
        Op::CommittedInstanceID => (false, G::InstanceId),
        Op::CommittedInstanceContributionToHitGroupIndex => (false, G::InstanceContribution),
        Op::CommittedGeometryIndex => (false, G::GeometryIndex),
        Op::CommittedPrimitiveIndex => (false, G::PrimitiveIndex),
        Op::CommittedObjectRayOrigin => (false, G::ObjectRayOrigin),
        Op::CommittedObjectRayDirection => (false, G::ObjectRayDirection),
        Op::CommittedObjectToWorld3x4 => (false, G::ObjectToWorld3x4),
        Op::CommittedObjectToWorld4x3 => (false, G::ObjectToWorld4x3),
        Op::CommittedWorldToObject3x4 => (false, G::WorldToObject3x4),
        Op::CommittedWorldToObject4x3 => (false, G::WorldToObject4x3),
        Op::CommittedTriangleBarycentrics => (false, G::Barycentrics),
        Op::CommittedTriangleFrontFace => (false, G::FrontFace),
        // The rest are not getters of a hit; `call` handles them before.
        Op::TraceRayInline
        | Op::Proceed
        | Op::Abort
        | Op::CommitNonOpaqueTriangleHit
        | Op::CommitProceduralPrimitiveHit
        | Op::CommittedStatus
        | Op::RayFlags
        | Op::WorldRayOrigin
        | Op::WorldRayDirection
        | Op::RayTMin
        | Op::CommittedRayT => unreachable!("{op:?} is not a hit getter"),
    }
}

fn no_candidate(name: &str, what: &str) -> String {
    format!(
        "RayQuery.{name}() needs {what}, but the last Proceed() did not return one (DXR leaves this undefined)"
    )
}

fn commit(tr: &mut Traced, h: Hit) {
    tr.committed = Some(h);
    tr.tmax = h.t;
    if tr.flags & ray_flags::ACCEPT_FIRST_HIT_AND_END_SEARCH != 0 {
        tr.done = true;
    }
}

/// Advances to the next candidate the shader must decide on; opaque triangles on the way commit
/// themselves.
fn proceed(tr: &mut Traced) -> bool {
    tr.candidate = None;
    while !tr.done && tr.next < tr.candidates.len() {
        let h = tr.candidates[tr.next];
        tr.next += 1;
        if h.triangle.is_some() {
            if !(h.t > tr.ray.tmin && h.t < tr.tmax) {
                continue;
            }
            if h.opaque {
                commit(tr, h);
                continue;
            }
        }
        tr.candidate = Some(h);
        return true;
    }
    tr.done = true;
    false
}

fn trace_ray_inline(inv: &Inv, depth: u32, handle: u32, args: &[u32; 12]) -> R<()> {
    let accel = args[0];
    let dynamic = args[1];
    let mask = args[2];
    // SAFETY: words 3..11 are the RayDesc the generated code copied in.
    let rd: RayDesc = unsafe { std::ptr::read_unaligned(args[3..11].as_ptr() as *const RayDesc) };
    let (template, query_flags) = {
        let t = inv.thread.borrow();
        let q = &t.queries[handle as usize];
        (q.template_flags, q.query_flags)
    };
    let mut omm_fault = None;
    let flags = template | dynamic;
    if flags & ray_flags::SKIP_CLOSEST_HIT_SHADER != 0 {
        return Err(
            "RayQuery.TraceRayInline() was given RAY_FLAG_SKIP_CLOSEST_HIT_SHADER, which DXR forbids for inline ray tracing"
                .into(),
        );
    }
    let ray = RayInput {
        origin: rd.origin,
        direction: rd.direction,
        tmin: rd.tmin,
        tmax: rd.tmax,
    };
    {
        let mut t = inv.thread.borrow_mut();
        t.counts.rays += 1;
        if ray_flags::invalid_combination(flags).is_some() {
            t.counts.invalid_flags += 1;
        }
        if !ray.is_valid() {
            // [policy] as for TraceRay: an invalid ray finds nothing.
            t.counts.invalid_rays += 1;
        }
    }
    let mut candidates = Vec::new();
    // As for TraceRay: the counting walk only when the dispatch draws heatmaps.
    let counted = inv.shared.heatmap;
    let counter = dxr_scene::WalkCounter::default();
    if let (Some(a), true) = (inv.shared.bindings.accel(accel), ray.is_valid()) {
        let tlas = &a.tlas;
        let mut visit = |c: &dxr_scene::Candidate, _: &RayInput| {
            let inst = &tlas.instances[c.instance as usize].desc;
            let Some(blas) = &inst.blas else {
                return dxr_scene::Decision::Ignore;
            };
            let geom = &blas.geometries[c.geometry as usize];
            // As in TraceRay: a micromap's state stands in for the geometry's flag.
            let mut geometry_opaque = geom.opaque;
            if let Some((_, bary, _)) = c.triangle {
                if let Some(state) = omm_state(geom, inst, flags, c.primitive, bary) {
                    if query_flags & ALLOW_OPACITY_MICROMAPS == 0 {
                        omm_fault = Some(format!(
                            "RayQuery.TraceRayInline() met an opacity micromap (instance {} geometry {} primitive {}), but the query's type does not allow them: declare it RayQuery<FLAGS, RAYQUERY_FLAG_ALLOW_OPACITY_MICROMAPS>",
                            c.instance, c.geometry, c.primitive
                        ));
                        return dxr_scene::Decision::End;
                    }
                    if state == dxr_scene::omm_state::TRANSPARENT {
                        return dxr_scene::Decision::Ignore;
                    }
                    geometry_opaque = state == dxr_scene::omm_state::OPAQUE;
                }
            }
            let Some(Survivor { opaque, front }) =
                cull(inst, geometry_opaque, c.triangle.map(|t| t.2), flags)
            else {
                return dxr_scene::Decision::Ignore;
            };
            candidates.push(Hit {
                t: c.triangle.map_or(0.0, |t| t.0),
                instance: c.instance,
                geometry: c.geometry,
                primitive: c.primitive,
                triangle: c.triangle.map(|(_, bary, _)| (bary, front)),
                opaque,
            });
            dxr_scene::Decision::Ignore
        };
        let skip_tri = flags & ray_flags::SKIP_TRIANGLES != 0;
        let skip_box = flags & ray_flags::SKIP_PROCEDURAL_PRIMITIVES != 0;
        if counted {
            tlas.traverse_counted(&ray, mask, skip_tri, skip_box, &counter, &mut visit);
        } else {
            tlas.traverse(&ray, mask, skip_tri, skip_box, &mut visit);
        }
    }
    if let Some(e) = omm_fault {
        return Err(e);
    }
    let mut thread = inv.thread.borrow_mut();
    if let Some(h) = thread.heat.as_mut() {
        h.add_walk(&counter);
    }
    if inv.traced() {
        let v = |v: [f32; 3]| format!("({}, {}, {})", v[0], v[1], v[2]);
        let text = format!(
            "RayQuery {handle}: TraceRayInline: origin {} direction {} t [{}, {}] flags {flags:#x} mask {:#04x}: {} candidates after culling",
            v(ray.origin),
            v(ray.direction),
            ray.tmin,
            ray.tmax,
            mask & 0xFF,
            candidates.len()
        );
        thread.trace(inv.shared.print_limit, depth, text);
    }
    thread.queries[handle as usize].traced = Some(Traced {
        accel,
        flags,
        ray,
        candidates,
        next: 0,
        candidate: None,
        committed: None,
        tmax: ray.tmax,
        done: false,
    });
    Ok(())
}

/// A hit for the trace log (a procedural candidate has no t until it is committed).
fn describe(h: &Hit, committed: bool) -> String {
    let what = match h.triangle {
        Some((bary, front)) => format!(
            "triangle t={} barycentrics ({}, {}) {}{}",
            h.t,
            bary[0],
            bary[1],
            if front { "front-facing" } else { "back-facing" },
            if h.opaque { ", opaque" } else { ", non-opaque" }
        ),
        None if committed => format!("procedural primitive t={}", h.t),
        None => "procedural primitive".into(),
    };
    format!(
        "instance {} geometry {} primitive {}: {what}",
        h.instance, h.geometry, h.primitive
    )
}
