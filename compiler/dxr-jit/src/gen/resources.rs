//! Resource descriptors, run-time-bound resource-array elements, texel and byte addresses.

use super::*;

impl Gen<'_, '_> {
    pub(super) fn resource_desc(&mut self, slot: u32) -> Value {
        if slot & dxr_abi::RESOURCE_ALIAS_BIT != 0 {
            // An element chosen at run time: bound by the BindResource before its use.
            let var = self.alias_var(slot);
            return self.b.use_var(var);
        }
        let table = self
            .b
            .ins()
            .load(PTR, flags(), self.ctx, ctx_offsets::RESOURCES);
        self.b
            .ins()
            .iadd_imm_s(table, (slot as i64) * rd::SIZE as i64)
    }

    /// The address of `size` bytes at byte `addr` of a byte-address buffer, and whether they are
    /// inside it.
    pub(super) fn raw_address(
        &mut self,
        g: ir::GlobalId,
        addr: Value,
        size: u32,
    ) -> R<(Value, Value)> {
        let ir::GlobalKind::Resource { slot, .. } = self.m.global(g).kind else {
            return invariant("raw access to a non-resource");
        };
        let desc = self.resource_desc(slot);
        let data = self.b.ins().load(PTR, flags(), desc, rd::DATA);
        let len = self.b.ins().load(types::I64, flags(), desc, rd::LEN);
        let a64 = self.b.ins().uextend(PTR, addr);
        let end = self.b.ins().iadd_imm_s(a64, size as i64);
        let ok = self.b.ins().icmp(IntCC::UnsignedLessThanOrEqual, end, len);
        let zero = self.b.ins().iconst(PTR, 0);
        let off = self.b.ins().select(ok, a64, zero);
        let ptr = self.b.ins().iadd(data, off);
        Ok((ptr, ok))
    }

    /// Texel `coord` of texture global `g` (uint2; (x, y, layer) for textures of layers): its
    /// address (that of texel 0 when outside), whether it is inside the texture, and the texel
    /// type. The one bounds-checked texel address of loads, stores and texel places.
    pub(super) fn texel(&mut self, g: ir::GlobalId, coord: Value) -> R<(Value, Value, Type)> {
        use ir::ResourceType as RT;
        let (slot, k, n, layered) = match &self.m.global(g).kind {
            ir::GlobalKind::Resource {
                slot,
                ty: RT::RwTexture2D(k, n) | RT::Texture2D(k, n),
            } => (*slot, *k, *n, false),
            ir::GlobalKind::Resource {
                slot,
                ty: RT::Texture(_, k, n, _),
            } => (*slot, *k, *n, true),
            _ => return invariant("a texel of a non-texture"),
        };
        let desc = self.resource_desc(slot);
        let data = self.b.ins().load(PTR, flags(), desc, rd::DATA);
        let w = self.b.ins().load(types::I32, flags(), desc, rd::WIDTH);
        let h = self.b.ins().load(types::I32, flags(), desc, rd::HEIGHT);
        let x = self.b.ins().extractlane(coord, 0);
        let y = self.b.ins().extractlane(coord, 1);
        let inx = self.b.ins().icmp(IntCC::UnsignedLessThan, x, w);
        let iny = self.b.ins().icmp(IntCC::UnsignedLessThan, y, h);
        let mut inb = self.b.ins().band(inx, iny);
        let [x64, y64, w64, h64] = [x, y, w, h].map(|v| self.b.ins().uextend(PTR, v));
        // Row index: y, or z·h + y for a texture of layers.
        let row = if layered {
            let d = self.b.ins().load(types::I32, flags(), desc, rd::DEPTH);
            let z = self.b.ins().extractlane(coord, 2);
            let inz = self.b.ins().icmp(IntCC::UnsignedLessThan, z, d);
            inb = self.b.ins().band(inb, inz);
            let z64 = self.b.ins().uextend(PTR, z);
            let layer = self.b.ins().imul(z64, h64);
            self.b.ins().iadd(layer, y64)
        } else {
            y64
        };
        let row = self.b.ins().imul(row, w64);
        let idx = self.b.ins().iadd(row, x64);
        let bytes = self.b.ins().imul_imm_s(idx, 4 * n as i64);
        let zero = self.b.ins().iconst(PTR, 0);
        let bytes = self.b.ins().select(inb, bytes, zero);
        let addr = self.b.ins().iadd(data, bytes);
        Ok((addr, inb, Type::vec(k, n)))
    }

    /// A binding slot as an i32 for host calls: constant, or an alias's element slot (−1 when
    /// its index was out of range).
    /// The binding slots of a sampling expression's texture and sampler.
    pub(super) fn texture_sampler_slots(
        &self,
        texture: ir::GlobalId,
        sampler: ir::GlobalId,
    ) -> R<(u32, u32)> {
        match (&self.m.global(texture).kind, &self.m.global(sampler).kind) {
            (
                ir::GlobalKind::Resource { slot: ts, .. },
                ir::GlobalKind::Resource { slot: ss, .. },
            ) => Ok((*ts, *ss)),
            _ => invariant("sampling from a non-resource"),
        }
    }

    pub(super) fn slot_value(&mut self, slot: u32) -> Value {
        if slot & dxr_abi::RESOURCE_ALIAS_BIT == 0 {
            return self.iconst(slot as i64);
        }
        let var = self.alias_slot_var(slot);
        self.b.use_var(var)
    }

    pub(super) fn alias_slot_var(&mut self, slot: u32) -> Variable {
        if let Some(v) = self.alias_slots.get(&slot) {
            return *v;
        }
        let v = self.b.declare_var(types::I32);
        self.alias_slots.insert(slot, v);
        v
    }

    pub(super) fn alias_var(&mut self, slot: u32) -> Variable {
        if let Some(v) = self.aliases.get(&slot) {
            return *v;
        }
        let v = self.b.declare_var(PTR);
        self.aliases.insert(slot, v);
        v
    }

    /// Starts every resource alias of the function at the null descriptor, so each path has a
    /// value (BindResource then points it at an element).
    pub(super) fn init_aliases(&mut self, b: &ir::Block) {
        for (st, _) in b {
            match st {
                ir::Stmt::BindResource { alias, .. } if !self.aliases.contains_key(alias) => {
                    let table = self
                        .b
                        .ins()
                        .load(PTR, flags(), self.ctx, ctx_offsets::RESOURCES);
                    let null = self.b.ins().iadd_imm_s(table, -(rd::SIZE as i64));
                    let var = self.alias_var(*alias);
                    self.b.def_var(var, null);
                    let minus_one = self.iconst(-1);
                    let svar = self.alias_slot_var(*alias);
                    self.b.def_var(svar, minus_one);
                }
                ir::Stmt::If(_, t, e) | ir::Stmt::Loop(t, e) => {
                    self.init_aliases(t);
                    self.init_aliases(e);
                }
                _ => {}
            }
        }
    }

    pub(super) fn bind_resource(
        &mut self,
        alias: u32,
        first: u32,
        count: u32,
        index: ir::ExprId,
    ) -> R<()> {
        let i = self.expr(index)?;
        let inb = self
            .b
            .ins()
            .icmp_imm_s(IntCC::UnsignedLessThan, i, count as i64);
        let i64v = self.b.ins().uextend(types::I64, i);
        let slot = self.b.ins().iadd_imm_s(i64v, first as i64);
        let null = self.b.ins().iconst(types::I64, -1);
        let slot = self.b.ins().select(inb, slot, null);
        let table = self
            .b
            .ins()
            .load(PTR, flags(), self.ctx, ctx_offsets::RESOURCES);
        let off = self.b.ins().imul_imm_s(slot, rd::SIZE as i64);
        let desc = self.b.ins().iadd(table, off);
        let var = self.alias_var(alias);
        self.b.def_var(var, desc);
        let slot32 = self.b.ins().ireduce(types::I32, slot);
        let svar = self.alias_slot_var(alias);
        self.b.def_var(svar, slot32);
        Ok(())
    }
}
