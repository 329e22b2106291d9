//! Loads, stores and copies of typed values: private memory, buffers, constant buffers.

use super::*;

impl Gen<'_, '_> {
    pub(super) fn slot(&mut self, size: u32) -> StackSlot {
        self.b.create_sized_stack_slot(StackSlotData::new(
            StackSlotKind::ExplicitSlot,
            size.max(4),
            4,
        ))
    }

    pub(super) fn mem_scalar(k: ScalarKind) -> cl::Type {
        match k {
            ScalarKind::Float => types::F32,
            ScalarKind::Double => types::F64,
            ScalarKind::Int64 | ScalarKind::Uint64 => types::I64,
            _ => types::I32,
        }
    }

    pub(super) fn load_scalar(&mut self, k: ScalarKind, addr: Value, off: i32) -> Value {
        let v = self.b.ins().load(Self::mem_scalar(k), flags(), addr, off);
        if k == ScalarKind::Bool {
            self.b.ins().icmp_imm_s(IntCC::NotEqual, v, 0)
        } else {
            v
        }
    }

    pub(super) fn store_scalar(&mut self, k: ScalarKind, v: Value, addr: Value, off: i32) {
        let v = if k == ScalarKind::Bool {
            self.b.ins().uextend(types::I32, v)
        } else {
            v
        };
        self.b.ins().store(flags(), v, addr, off);
    }

    /// Lane `i` of a value of type `t`, as a scalar of the element kind.
    pub(super) fn lane(&mut self, v: Value, t: &Type, i: u8) -> Value {
        match t {
            Type::Vector(k, _) if k.is_64bit() => self.load_scalar(*k, v, 8 * i as i32),
            Type::Vector(k, _) => {
                let x = self.b.ins().extractlane(v, i);
                if *k == ScalarKind::Bool {
                    self.b.ins().ireduce(types::I8, x)
                } else {
                    x
                }
            }
            _ => v,
        }
    }

    /// A vector of kind `k` from scalar lanes (1 lane gives the scalar itself).
    pub(super) fn build(&mut self, k: ScalarKind, lanes: &[Value]) -> Value {
        if lanes.len() == 1 {
            return lanes[0];
        }
        if k.is_64bit() {
            let s = self.slot(8 * lanes.len() as u32);
            let dst = self.b.ins().stack_addr(PTR, s, 0);
            for (i, l) in lanes.iter().enumerate() {
                self.store_scalar(k, *l, dst, 8 * i as i32);
            }
            return dst;
        }
        let widen = |g: &mut Self, v: Value| {
            if k == ScalarKind::Bool {
                g.b.ins().uextend(types::I32, v)
            } else {
                v
            }
        };
        let ty = if k == ScalarKind::Float {
            types::F32X4
        } else {
            types::I32X4
        };
        // Lanes taken from a vector of this type at their own position (`float4(v.xyz, 1)`)
        // start from that vector; otherwise the first lane is splat. Only the lanes not yet in
        // place are inserted.
        let in_place = |g: &Self, l: Value, i: usize| -> Option<Value> {
            let cl::ValueDef::Result(inst, _) = g.b.func.dfg.value_def(l) else {
                return None;
            };
            match g.b.func.dfg.insts[inst] {
                cl::InstructionData::BinaryImm8 {
                    opcode: cl::Opcode::Extractlane,
                    imm,
                    arg,
                } if imm as usize == i && g.b.func.dfg.value_type(arg) == ty => Some(arg),
                _ => None,
            }
        };
        let base = (k != ScalarKind::Bool)
            .then(|| {
                lanes
                    .iter()
                    .enumerate()
                    .find_map(|(i, l)| in_place(self, *l, i))
            })
            .flatten();
        let mut v = match base {
            Some(b) => b,
            None => {
                let first = widen(self, lanes[0]);
                self.b.ins().splat(ty, first)
            }
        };
        for (i, l) in lanes.iter().enumerate() {
            let placed = match base {
                Some(b) => in_place(self, *l, i) == Some(b),
                // The splat holds the first lane's value everywhere.
                None => *l == lanes[0],
            };
            if !placed {
                let l = widen(self, *l);
                v = self.b.ins().insertlane(v, l, i as u8);
            }
        }
        v
    }

    pub(super) fn load_value(&mut self, t: &Type, addr: Value, off: i32) -> R<Value> {
        // RayQuery handles and resources in memory (slot + 1) are `uint`s.
        let t = if let Type::RayQuery(_) | Type::Resource(_) = t {
            &Type::UINT
        } else {
            t
        };
        if matches!(t, Type::Matrix(..)) || is_wide(t) {
            // A matrix value is the address of its row-major elements: copy them out.
            let size = self.m.size_of(t);
            let s = self.slot(size);
            let dst = self.b.ins().stack_addr(PTR, s, 0);
            self.copy_bytes(dst, 0, addr, off, size);
            return Ok(dst);
        }
        let (Some(k), Some(n)) = (t.scalar_kind(), t.components()) else {
            return invariant("load of a non-value type");
        };
        if let Some(vt) = packed_vector(k, n) {
            // Two lanes as one 8-byte load, a third inserted, four as one 16-byte load (the
            // same bytes the lanes would read; no alignment is assumed). Lanes past `n` are
            // zero, and nothing reads them.
            let unaligned = MemFlagsData::new().with_notrap();
            if n == 4 {
                return Ok(self.b.ins().load(vt, unaligned, addr, off));
            }
            let pair = self.b.ins().load(types::F64, unaligned, addr, off);
            let v = self.b.ins().scalar_to_vector(types::F64X2, pair);
            let mut v = self.bitcast_to(v, vt);
            if n == 3 {
                let z = self.b.ins().load(vt.lane_type(), unaligned, addr, off + 8);
                v = self.b.ins().insertlane(v, z, 2);
            }
            return Ok(v);
        }
        let lanes: Vec<Value> = (0..n)
            .map(|i| self.load_scalar(k, addr, off + 4 * i as i32))
            .collect();
        Ok(self.build(k, &lanes))
    }

    pub(super) fn store_value(&mut self, t: &Type, v: Value, addr: Value, off: i32) -> R<()> {
        let t = if let Type::RayQuery(_) | Type::Resource(_) = t {
            &Type::UINT
        } else {
            t
        };
        if matches!(t, Type::Matrix(..)) || is_wide(t) {
            let size = self.m.size_of(t);
            self.copy_bytes(addr, off, v, 0, size);
            return Ok(());
        }
        let (Some(k), Some(n)) = (t.scalar_kind(), t.components()) else {
            return invariant("store of a non-value type");
        };
        if packed_vector(k, n).is_some() {
            // As the loads: whole 8- and 16-byte stores of exactly the lanes' bytes.
            let unaligned = MemFlagsData::new().with_notrap();
            if n == 4 {
                self.b.ins().store(unaligned, v, addr, off);
                return Ok(());
            }
            let pairs = self.bitcast_to(v, types::F64X2);
            let pair = self.b.ins().extractlane(pairs, 0);
            self.b.ins().store(unaligned, pair, addr, off);
            if n == 3 {
                let z = self.b.ins().extractlane(v, 2);
                self.b.ins().store(unaligned, z, addr, off + 8);
            }
            return Ok(());
        }
        for i in 0..n {
            let l = self.lane(v, t, i);
            self.store_scalar(k, l, addr, off + 4 * i as i32);
        }
        Ok(())
    }

    /// Copies an r×c matrix between row-major memory and buffer memory stored column by
    /// column: `to_columns` writes `dst` column-major from a row-major `src`, else the reverse.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn transpose_copy(
        &mut self,
        dst: Value,
        doff: i32,
        src: Value,
        soff: i32,
        k: ScalarKind,
        r: u8,
        c: u8,
        to_columns: bool,
    ) {
        let w = k.size() as i32;
        let t = Self::mem_scalar(k);
        for i in 0..r as i32 {
            for j in 0..c as i32 {
                let (row, col) = ((i * c as i32 + j) * w, (j * r as i32 + i) * w);
                let (so, d) = if to_columns { (row, col) } else { (col, row) };
                let v = self.b.ins().load(t, flags(), src, soff + so);
                self.b.ins().store(flags(), v, dst, doff + d);
            }
        }
    }

    /// Whether a place is in buffer memory (a structured or typed buffer's elements).
    pub(super) fn in_buffer(&self, p: &ir::Place) -> bool {
        matches!(p.root, ir::PlaceRoot::Global(g) if matches!(
            self.m.global(g).kind,
            ir::GlobalKind::Resource { ty: ir::ResourceType::Buffer { .. }, .. }
        ))
    }

    pub(super) fn has_matrix(&self, t: &Type) -> bool {
        match t {
            Type::Matrix(..) => true,
            Type::Array(e, _) => self.has_matrix(e),
            Type::Struct(s) => self
                .m
                .struct_def(*s)
                .fields
                .iter()
                .any(|(_, f)| self.has_matrix(f)),
            _ => false,
        }
    }

    /// Copies an aggregate between buffer memory (`*_buf`) and private memory, converting the
    /// matrices inside that the buffer stores column by column (those not `row_major`).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn copy_typed(
        &mut self,
        dst: Value,
        doff: i32,
        dst_buf: bool,
        src: Value,
        soff: i32,
        src_buf: bool,
        ty: &Type,
        row_major: bool,
    ) {
        match ty {
            Type::Struct(s) => {
                let fields = self.m.struct_def(*s).fields.clone();
                for (i, (_, ft)) in fields.iter().enumerate() {
                    let o = self.m.field_offset(*s, i as u32) as i32;
                    let rm = self.m.row_major_fields.contains(&(s.0, i as u32));
                    self.copy_typed(dst, doff + o, dst_buf, src, soff + o, src_buf, ft, rm);
                }
            }
            Type::Array(e, n) if self.has_matrix(e) => {
                let stride = self.m.size_of(e) as i32;
                for i in 0..*n as i32 {
                    let o = i * stride;
                    self.copy_typed(dst, doff + o, dst_buf, src, soff + o, src_buf, e, row_major);
                }
            }
            Type::Matrix(k, r, c) if !row_major && src_buf != dst_buf => {
                self.transpose_copy(dst, doff, src, soff, *k, *r, *c, dst_buf);
            }
            t => {
                let size = self.m.size_of(t);
                match (t.scalar_kind(), t.components()) {
                    // 32-bit scalars and vectors in the pieces `store_value` writes them in, so
                    // that a copy just after the stores reads each piece from one store: a
                    // load across two stores is not forwarded from the store buffer and waits
                    // until both have reached the cache.
                    (Some(_), Some(n)) if size == 4 * n as u32 && n <= 4 => {
                        let pieces: &[(i32, cranelift_codegen::ir::Type)] = match n {
                            1 => &[(0, types::I32)],
                            2 => &[(0, types::I64)],
                            3 => &[(0, types::I64), (8, types::I32)],
                            _ => &[(0, types::I64), (8, types::I64)],
                        };
                        for &(o, ty) in pieces {
                            let v = self.b.ins().load(ty, flags(), src, soff + o);
                            self.b.ins().store(flags(), v, dst, doff + o);
                        }
                    }
                    _ => self.copy_bytes(dst, doff, src, soff, size),
                }
            }
        }
    }

    /// Copies a value of type `ty` between two places of private memory, piece by piece as
    /// [`Self::copy_typed`] does.
    pub(super) fn copy_value(&mut self, dst: Value, doff: i32, src: Value, soff: i32, ty: &Type) {
        self.copy_typed(dst, doff, false, src, soff, false, ty, false);
    }

    pub(super) fn copy_bytes(&mut self, dst: Value, doff: i32, src: Value, soff: i32, size: u32) {
        let mut o = 0i32;
        while o + 8 <= size as i32 {
            let v = self.b.ins().load(types::I64, flags(), src, soff + o);
            self.b.ins().store(flags(), v, dst, doff + o);
            o += 8;
        }
        while o + 4 <= size as i32 {
            let v = self.b.ins().load(types::I32, flags(), src, soff + o);
            self.b.ins().store(flags(), v, dst, doff + o);
            o += 4;
        }
    }

    pub(super) fn zero_bytes(&mut self, dst: Value, doff: i32, size: u32) {
        let z64 = self.b.ins().iconst(types::I64, 0);
        let z32 = self.iconst(0);
        let mut o = 0i32;
        while o + 8 <= size as i32 {
            self.b.ins().store(flags(), z64, dst, doff + o);
            o += 8;
        }
        while o + 4 <= size as i32 {
            self.b.ins().store(flags(), z32, dst, doff + o);
            o += 4;
        }
    }

    /// Runs `body` only when `valid` (i8) is true.
    pub(super) fn guarded(
        &mut self,
        valid: Option<Value>,
        body: impl FnOnce(&mut Self) -> R<()>,
    ) -> R<()> {
        match valid {
            None => body(self),
            Some(v) => {
                let then = self.b.create_block();
                let done = self.b.create_block();
                self.b.ins().brif(v, then, &[], done, &[]);
                self.b.switch_to_block(then);
                body(self)?;
                self.b.ins().jump(done, &[]);
                self.b.switch_to_block(done);
                Ok(())
            }
        }
    }

    /// A whole constant-buffer field (no path) of aggregate type: its `row_major` and type.
    pub(super) fn cbuffer_field(&self, p: &ir::Place) -> Option<(bool, Type)> {
        match (p.root, p.path.is_empty()) {
            (ir::PlaceRoot::Global(g), true) => match &self.m.global(g).kind {
                ir::GlobalKind::CBufferField { row_major, ty, .. }
                    if matches!(ty, Type::Struct(_) | Type::Array(..)) =>
                {
                    Some((*row_major, ty.clone()))
                }
                _ => None,
            },
            _ => None,
        }
    }

    /// Copies a value of type `ty` from constant-buffer layout at `src + so` to private layout at
    /// `dst + doff` (the layouts of `ir::Module::cbuffer_size`).
    pub(super) fn cbuffer_copy(
        &mut self,
        ty: &Type,
        src: Value,
        so: i32,
        dst: Value,
        doff: i32,
        row_major: bool,
    ) -> R<()> {
        let word = |g: &mut Self, s: i32, d: i32| {
            let v = g.b.ins().load(types::I32, flags(), src, so + s);
            g.b.ins().store(flags(), v, dst, doff + d);
        };
        match ty {
            Type::Scalar(_) | Type::Vector(..) => {
                for i in 0..(self.m.size_of(ty) / 4) as i32 {
                    word(self, i * 4, i * 4);
                }
            }
            Type::Matrix(_, r, c) => {
                for i in 0..*r as i32 {
                    for j in 0..*c as i32 {
                        let s = if row_major {
                            i * 16 + j * 4
                        } else {
                            j * 16 + i * 4
                        };
                        word(self, s, (i * *c as i32 + j) * 4);
                    }
                }
            }
            Type::Array(e, n) => {
                let Some((es, _)) = self.m.cbuffer_size(e, row_major) else {
                    return invariant("array element without constant-buffer layout");
                };
                let stride = es.div_ceil(16) * 16;
                let ps = self.m.size_of(e);
                for i in 0..*n {
                    self.cbuffer_copy(
                        e,
                        src,
                        so + (i * stride) as i32,
                        dst,
                        doff + (i * ps) as i32,
                        row_major,
                    )?;
                }
            }
            Type::Struct(s) => {
                let Some(offsets) = self.m.cbuffer_field_offsets(*s, row_major) else {
                    return invariant("struct without constant-buffer layout");
                };
                let fields = self.m.struct_def(*s).fields.clone();
                for (i, ((_, ft), co)) in fields.iter().zip(offsets).enumerate() {
                    let po = self.m.field_offset(*s, i as u32);
                    self.cbuffer_copy(ft, src, so + co as i32, dst, doff + po as i32, row_major)?;
                }
            }
            _ => return invariant("constant-buffer copy of a non-numeric type"),
        }
        Ok(())
    }

    /// A value of type `ty` loaded from `addr` when `ok`, else zero: the bounds-checked read
    /// of raw buffer words and texels. `fallback` is the block parameter's type when `ty` has
    /// no value type of its own.
    pub(super) fn load_if(
        &mut self,
        ty: &Type,
        addr: Value,
        ok: Value,
        fallback: cl::Type,
    ) -> R<Value> {
        let done = self.b.create_block();
        let vt = value_type(ty).unwrap_or(fallback);
        self.b.append_block_param(done, vt);
        let then = self.b.create_block();
        let z = self.zero(ty)?;
        self.b
            .ins()
            .brif(ok, then, &[], done, &[BlockArg::Value(z)]);
        self.b.switch_to_block(then);
        let v = self.load_value(ty, addr, 0)?;
        self.b.ins().jump(done, &[BlockArg::Value(v)]);
        self.b.switch_to_block(done);
        Ok(self.b.block_params(done)[0])
    }
}

/// The register type of a 2- to 4-lane vector that loads and stores as packed bytes: 32-bit
/// lanes whose memory form is their register form (not `bool`, which memory holds as any
/// nonzero word).
fn packed_vector(k: ScalarKind, n: u8) -> Option<cl::Type> {
    match k {
        _ if !(2..=4).contains(&n) => None,
        ScalarKind::Float => Some(types::F32X4),
        ScalarKind::Int | ScalarKind::Uint => Some(types::I32X4),
        _ => None,
    }
}
