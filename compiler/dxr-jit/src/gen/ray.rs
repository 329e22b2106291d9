//! `TraceRay` and `RayQuery` lowered to their host calls.

use super::*;

impl Gen<'_, '_> {
    pub(super) fn trace_ray(&mut self, t: &ir::TraceRay) -> R<()> {
        use dxr_abi::TraceRayArgs as A;
        let ir::GlobalKind::Resource { slot, .. } = self.m.global(t.accel).kind else {
            return invariant("TraceRay on a non-resource");
        };
        let vals = [
            self.expr(t.flags)?,
            self.expr(t.mask)?,
            self.expr(t.contribution)?,
            self.expr(t.multiplier)?,
            self.expr(t.miss)?,
        ];
        let ss = self.slot(std::mem::size_of::<A>() as u32);
        let args = self.b.ins().stack_addr(PTR, ss, 0);
        let accel = self.slot_value(slot);
        self.b
            .ins()
            .store(flags(), accel, args, offset_of!(A, accel_slot) as i32);
        let offs = [
            offset_of!(A, ray_flags),
            offset_of!(A, instance_mask),
            offset_of!(A, ray_contribution),
            offset_of!(A, geometry_multiplier),
            offset_of!(A, miss_index),
        ];
        for (v, o) in vals.iter().zip(offs) {
            self.b.ins().store(flags(), *v, args, o as i32);
        }
        let psize = self.m.size_of(&Type::Struct(t.payload_type));
        let ps = self.iconst(psize as i64);
        self.b
            .ins()
            .store(flags(), ps, args, offset_of!(A, payload_size) as i32);
        let pid = self.iconst(self.m.layout_id(t.payload_type) as i64);
        self.b
            .ins()
            .store(flags(), pid, args, offset_of!(A, payload_type) as i32);
        let (ra, ro, _, rt) = self.address(&t.ray)?;
        if self.m.size_of(&rt) != std::mem::size_of::<dxr_abi::RayDesc>() as u32 {
            return invariant("TraceRay's ray is not a RayDesc");
        }
        // The ray as two 16-byte stores (origin and TMin, direction and TMax), each assembled
        // from loads of the pieces the RayDesc's stores wrote: the runtime reads the ray in
        // 16-byte halves, and a load is forwarded from the store buffer only when one store
        // holds it (across the 8 + 4 + 4-byte stores of a piecewise copy it waited until they
        // had reached the cache).
        let ray = offset_of!(A, ray) as i32;
        let float3 = Type::vec(ScalarKind::Float, 3);
        for half in [0, 16] {
            let xyz = self.load_value(&float3, ra, ro + half)?;
            let w = self.load_scalar(ScalarKind::Float, ra, ro + half + 12);
            let v = self.b.ins().insertlane(xyz, w, 3);
            self.b
                .ins()
                .store(MemFlagsData::new().with_notrap(), v, args, ray + half);
        }
        let (pa, po, _, _) = self.address(&t.payload)?;
        let payload = self.b.ins().iadd_imm_s(pa, po as i64);
        self.host_call(HostFn::TraceRay, &[args, payload])
    }

    /// A RayQuery method: 32-bit arguments (for TraceRayInline: accel slot, flags, mask and the
    /// 8 ray words) go in a buffer, up to 12 result words come back in another.
    pub(super) fn ray_query(
        &mut self,
        handle: Option<ir::ExprId>,
        op: Option<dxr_abi::RayQueryOp>,
        args: &[ir::ExprId],
        accel: Option<ir::GlobalId>,
        ray: Option<&ir::Place>,
        result: Option<ir::LocalId>,
    ) -> R<()> {
        let h = match handle {
            Some(h) => self.expr(h)?,
            None => self.iconst(-1),
        };
        let ss = self.slot(4 * 12);
        let buf = self.b.ins().stack_addr(PTR, ss, 0);
        let mut off = 0;
        if let Some(g) = accel {
            let ir::GlobalKind::Resource { slot, .. } = self.m.global(g).kind else {
                return invariant("TraceRayInline on a non-resource");
            };
            let s = self.slot_value(slot);
            self.b.ins().store(flags(), s, buf, 0);
            off = 4;
        }
        for a in args {
            let v = self.expr(*a)?;
            self.b.ins().store(flags(), v, buf, off);
            off += 4;
        }
        if let Some(r) = ray {
            let (ra, ro, _, rt) = self.address(r)?;
            self.copy_value(buf, off, ra, ro, &rt);
        }
        let os = self.slot(4 * 12);
        let out = self.b.ins().stack_addr(PTR, os, 0);
        // u32::MAX allocates a query.
        let opv = self.iconst(op.map_or(-1, |o| o as i64));
        self.host_call(HostFn::RayQuery, &[h, opv, buf, out])?;
        if let Some(l) = result {
            let ty = self.f.locals[l.0 as usize].ty.clone();
            let v = self.load_value(&ty, out, 0)?;
            self.write(&ir::Place::root(ir::PlaceRoot::Local(l)), v)?;
        }
        Ok(())
    }

    /// A hit object operation: the accelerator slot, the 32-bit arguments and the ray's 8
    /// words go in a buffer; the object, the payload or attributes by pointer; one result word.
    pub(super) fn hit_object(&mut self, h: &ir::HitObjectCall) -> R<()> {
        let ss = self.slot(4 * 16);
        let buf = self.b.ins().stack_addr(PTR, ss, 0);
        let mut off = 0;
        if let Some(g) = h.accel {
            let ir::GlobalKind::Resource { slot, .. } = self.m.global(g).kind else {
                return invariant("HitObject::TraceRay on a non-resource");
            };
            let s = self.slot_value(slot);
            self.b.ins().store(flags(), s, buf, 0);
            off = 4;
        }
        for a in &h.args {
            let v = self.expr(*a)?;
            self.b.ins().store(flags(), v, buf, off);
            off += 4;
        }
        if let Some(r) = &h.ray {
            let (ra, ro, _, rt) = self.address(r)?;
            self.copy_value(buf, off, ra, ro, &rt);
        }
        let hit = match &h.hit {
            Some(p) => {
                let (a, o, _, _) = self.address(p)?;
                self.b.ins().iadd_imm_s(a, o as i64)
            }
            None => self.b.ins().iconst(PTR, 0),
        };
        let (data, size, id) = match &h.data {
            Some((p, s)) => {
                let (a, o, _, _) = self.address(p)?;
                let ptr = self.b.ins().iadd_imm_s(a, o as i64);
                let size = self.iconst(self.m.size_of(&Type::Struct(*s)) as i64);
                let id = self.iconst(self.m.layout_id(*s) as i64);
                (ptr, size, id)
            }
            None => (self.b.ins().iconst(PTR, 0), self.iconst(0), self.iconst(0)),
        };
        let os = self.slot(4);
        let out = self.b.ins().stack_addr(PTR, os, 0);
        let opv = self.iconst(h.op as i64);
        self.host_call(HostFn::HitObject, &[opv, hit, buf, data, size, id, out])?;
        if let Some(l) = h.result {
            let ty = self.f.locals[l.0 as usize].ty.clone();
            let v = self.load_value(&ty, out, 0)?;
            self.write(&ir::Place::root(ir::PlaceRoot::Local(l)), v)?;
        }
        Ok(())
    }
}
