//! The DXR intrinsics: system values, `TraceRay`, `ReportHit`, `CallShader`, barriers, `RayQuery` methods.

use super::*;

impl Sema<'_> {
    pub(super) fn dxr_intrinsic(
        &mut self,
        cx: &mut FnCx,
        intrinsic: Intrinsic,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        use Intrinsic as I;
        let info = intrinsic.info();
        self.facts_of(cx.id).intrinsics.push((intrinsic, name.span));
        match intrinsic {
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
            | I::ObjectRayOrigin
            | I::ObjectRayDirection
            | I::ObjectToWorld3x4
            | I::ObjectToWorld4x3
            | I::WorldToObject3x4
            | I::WorldToObject4x3
            | I::ObjectToWorld
            | I::WorldToObject
            | I::HitKind => {
                debug_assert_eq!(info.kind, IntrinsicKind::SystemValue);
                if !self.arity(name, args, 0, span) {
                    return Val::Poison;
                }
                let Some(ty) = value_type(info.returns) else {
                    self.error(
                        Diagnostic::error(
                            "E0211",
                            name.span,
                            format!(
                                "`{}` returns a matrix; matrix types are not supported yet",
                                info.name
                            ),
                        )
                        .with_label("matrix-valued system value"),
                    );
                    return Val::Poison;
                };
                Val::Value(
                    cx.push(ExprKind::SystemValue(intrinsic), ty.clone(), span),
                    ty,
                )
            }
            I::WaveGetLaneCount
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
            | I::QuadAll => self.wave_intrinsic(cx, intrinsic, name, args, span),
            I::TraceRay => self.trace_ray(cx, name, args, span),
            I::HitObjectTraceRay
            | I::HitObjectInvoke
            | I::HitObjectFromRayQuery
            | I::HitObjectMakeMiss
            | I::HitObjectMakeNop
            | I::MaybeReorderThread => {
                let ser = info.name.strip_prefix("dx::").unwrap_or(info.name);
                self.ser_call(cx, ser, name, args, span)
            }
            I::Printf => self.printf(cx, name, args, span),
            I::GroupMemoryBarrier
            | I::GroupMemoryBarrierWithGroupSync
            | I::DeviceMemoryBarrier
            | I::DeviceMemoryBarrierWithGroupSync
            | I::AllMemoryBarrier
            | I::AllMemoryBarrierWithGroupSync => {
                if !self.arity(name, args, 0, span) {
                    return Val::Poison;
                }
                let (sync, device) = intrinsic.barrier_mode().unwrap_or_default();
                cx.emit(ir::Stmt::Barrier { sync, device }, span);
                Val::Void
            }
            I::IgnoreHit | I::AcceptHitAndEndSearch => {
                if !self.arity(name, args, 0, span) {
                    return Val::Poison;
                }
                let st = if intrinsic == I::IgnoreHit {
                    ir::Stmt::IgnoreHit
                } else {
                    ir::Stmt::AcceptHitAndEndSearch
                };
                cx.emit(st, span);
                Val::Void
            }
            I::ReportHit => {
                if !self.arity(name, args, 3, span) {
                    return Val::Poison;
                }
                let t = self
                    .value(cx, &args[0])
                    .and_then(|v| self.coerce(cx, v, &Type::FLOAT, args[0].span));
                let kind = self.uint_arg(cx, &args[1]);
                let attrs = self.attribute_arg(cx, &args[2], "the attributes of `ReportHit`");
                let (Some(t), Some(kind), Some((attributes, attr_type))) = (t, kind, attrs) else {
                    return Val::Poison;
                };
                if let Some(k) = const_u32(cx, kind) {
                    if k > 127 {
                        self.error(
                            Diagnostic::error(
                                "E0402",
                                args[1].span,
                                format!("hit kind {k} is outside 0..127"),
                            )
                            .with_label("user hit kinds are 0 to 127; 128 to 255 are reserved"),
                        );
                    }
                }
                let result = cx.temp(Type::BOOL);
                self.facts_of(cx.id)
                    .report_hits
                    .push((attr_type, args[2].span));
                cx.emit(
                    ir::Stmt::ReportHit {
                        t,
                        kind,
                        attributes,
                        attr_type,
                        result,
                    },
                    span,
                );
                Val::Place(ir::Place::root(ir::PlaceRoot::Local(result)), Type::BOOL)
            }
            I::CallShader => {
                if !self.arity(name, args, 2, span) {
                    return Val::Poison;
                }
                let index = self
                    .value(cx, &args[0])
                    .and_then(|v| self.coerce(cx, v, &Type::UINT, args[0].span));
                let param = self.struct_arg(cx, &args[1], "the parameter of `CallShader`");
                let (Some(index), Some((param, param_type))) = (index, param) else {
                    return Val::Poison;
                };
                if !self.writable(&param, args[1].span) {
                    return Val::Poison;
                }
                cx.emit(
                    ir::Stmt::CallShader {
                        index,
                        param,
                        param_type,
                    },
                    span,
                );
                Val::Void
            }
            I::HitObject => {
                for a in args {
                    let _ = self.expr(cx, a);
                }
                self.error(
                    Diagnostic::error(
                        "E0232",
                        name.span,
                        "`dx::HitObject` is not constructed with `(…)`",
                    )
                    .with_label("a hit object comes from a static function")
                    .with_note("use dx::HitObject::TraceRay, MakeMiss, MakeNop or FromRayQuery, or declare one (a NOP)"),
                );
                Val::Poison
            }
            // Not functions: a type and a storage class.
            I::RayQuery | I::Groupshared => {
                for a in args {
                    let _ = self.expr(cx, a);
                }
                self.error(
                    Diagnostic::error(
                        "E0212",
                        name.span,
                        format!("`{}` is not supported by the runtime yet", info.name),
                    )
                    .with_label("not implemented"),
                );
                Val::Poison
            }
        }
    }

    pub(super) fn trace_ray(
        &mut self,
        cx: &mut FnCx,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        match self.trace_ray_operands(cx, name, args, span) {
            Some(t) => {
                cx.emit(ir::Stmt::TraceRay(Box::new(t)), span);
                Val::Void
            }
            None => Val::Poison,
        }
    }

    /// The payload of a TraceRay or an Invoke: a writable variable of a user struct.
    pub(super) fn payload_arg(
        &mut self,
        cx: &mut FnCx,
        a: &ast::Expr,
        what: &str,
    ) -> Option<(ir::Place, ir::StructId)> {
        match self.expr(cx, a) {
            Val::Place(p, Type::Struct(s))
                if (s.0 as usize) >= crate::BUILTIN_STRUCTS.len() && Some(s) != self.hit_object =>
            {
                if self.forbid_hit_object(&Type::Struct(s), "in a payload", a.span) {
                    return None;
                }
                if self.writable(&p, a.span) {
                    Some((p, s))
                } else {
                    None
                }
            }
            Val::Poison => None,
            _ => {
                self.error(
                    Diagnostic::error(
                        "E0235",
                        a.span,
                        format!("{what} must be a variable of a user-defined struct type"),
                    )
                    .with_label("not a payload struct variable"),
                );
                None
            }
        }
    }

    /// The operands of `TraceRay` (and `dx::HitObject::TraceRay`), checked.
    pub(super) fn trace_ray_operands(
        &mut self,
        cx: &mut FnCx,
        name: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Option<ir::TraceRay> {
        if !self.arity(name, args, 8, span) {
            for a in args {
                let _ = self.expr(cx, a);
            }
            return None;
        }
        let accel = match self.expr(cx, &args[0]) {
            // A binding, or one held in memory (a local, a field, a function's result).
            Val::Place(p, Type::Resource(rt @ ir::ResourceType::AccelerationStructure)) => {
                Some(self.materialize_resource(cx, p, &rt, args[0].span))
            }
            Val::Poison => None,
            _ => {
                self.error(
                    Diagnostic::error(
                        "E0235",
                        args[0].span,
                        "the first argument of `TraceRay` must be a `RaytracingAccelerationStructure`",
                    )
                    .with_label("not an acceleration structure"),
                );
                None
            }
        };
        let mut uints = Vec::new();
        for a in &args[1..6] {
            uints.push(self.uint_arg(cx, a));
        }
        let ray = self.ray_desc_arg(cx, &args[6], "the seventh argument of `TraceRay`");
        let payload = self.payload_arg(cx, &args[7], "the payload of `TraceRay`");
        let (Some(accel), Some(ray), Some((payload, payload_type))) = (accel, ray, payload) else {
            return None;
        };
        let [Some(flags), Some(mask), Some(contribution), Some(multiplier), Some(miss)] = uints[..]
        else {
            return None;
        };
        if let Some(v) = const_u32(cx, flags) {
            if let Some(why) = dxr_abi::ray_flags::invalid_combination(v) {
                self.error(
                    Diagnostic::error(
                        "E0401",
                        args[1].span,
                        format!("invalid ray flags 0x{v:03X}: {why}"),
                    )
                    .with_label("DXR leaves this combination undefined"),
                );
            }
        }
        Some(ir::TraceRay {
            accel,
            flags,
            mask,
            contribution,
            multiplier,
            miss,
            ray,
            payload,
            payload_type,
        })
    }

    pub(super) fn ray_query_method(
        &mut self,
        cx: &mut FnCx,
        recv: Val,
        m: &ast::Ident,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let Some(op) = dxr_abi::RayQueryOp::from_name(&m.name) else {
            let names = dxr_abi::RayQueryOp::ALL.iter().map(|o| o.name());
            let hint = suggest(&m.name, names);
            self.error(
                Diagnostic::error(
                    "E0223",
                    m.span,
                    format!("`RayQuery` has no method `{}`", m.name),
                )
                .with_label("unknown method")
                .with_suggestion(hint),
            );
            return Val::Poison;
        };
        self.facts_of(cx.id)
            .intrinsics
            .push((Intrinsic::RayQuery, m.span));
        let Some((handle, _)) = self.use_value(cx, recv, span) else {
            return Val::Poison;
        };
        let (ret, kind) = (op.returns(), op.args());
        let mut out_args = Vec::new();
        let mut accel = None;
        let mut ray = None;
        match kind {
            dxr_abi::RayQueryArgs::None => {
                if !self.arity(m, args, 0, span) {
                    return Val::Poison;
                }
            }
            dxr_abi::RayQueryArgs::Float => {
                if !self.arity(m, args, 1, span) {
                    return Val::Poison;
                }
                let Some(t) = self
                    .value(cx, &args[0])
                    .and_then(|v| self.coerce(cx, v, &Type::FLOAT, args[0].span))
                else {
                    return Val::Poison;
                };
                out_args.push(t);
            }
            dxr_abi::RayQueryArgs::TraceRayInline => {
                if !self.arity(m, args, 4, span) {
                    return Val::Poison;
                }
                accel = match self.expr(cx, &args[0]) {
                    Val::Place(p, Type::Resource(rt @ ir::ResourceType::AccelerationStructure)) => {
                        Some(self.materialize_resource(cx, p, &rt, args[0].span))
                    }
                    Val::Poison => return Val::Poison,
                    _ => {
                        self.error(
                            Diagnostic::error(
                                "E0235",
                                args[0].span,
                                "the first argument must be a `RaytracingAccelerationStructure`",
                            )
                            .with_label("not an acceleration structure"),
                        );
                        return Val::Poison;
                    }
                };
                for a in &args[1..3] {
                    let Some(v) = self.uint_arg(cx, a) else {
                        return Val::Poison;
                    };
                    out_args.push(v);
                }
                ray = match self.expr(cx, &args[3]) {
                    Val::Place(p, Type::Struct(s)) if s == crate::types::RAY_DESC => Some(p),
                    Val::Poison => return Val::Poison,
                    _ => {
                        self.error(
                            Diagnostic::error(
                                "E0235",
                                args[3].span,
                                "the ray must be a `RayDesc` variable",
                            )
                            .with_label("not a RayDesc"),
                        );
                        return Val::Poison;
                    }
                };
            }
        }
        let result = value_type(ret)
            .filter(|t| *t != Type::Void)
            .map(|t| (cx.temp(t.clone()), t));
        cx.emit(
            ir::Stmt::RayQuery {
                handle: Some(handle),
                op: Some(op),
                args: out_args,
                accel,
                ray,
                result: result.as_ref().map(|r| r.0),
            },
            span,
        );
        match result {
            Some((l, t)) => Val::Place(ir::Place::root(ir::PlaceRoot::Local(l)), t),
            None => Val::Void,
        }
    }
}
