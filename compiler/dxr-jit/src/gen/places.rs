//! Places (locals, parameters, globals, buffer elements, fields, lanes) read and written.

use super::*;

impl Gen<'_, '_> {
    pub(super) fn root_type(&self, r: ir::PlaceRoot) -> Type {
        match r {
            ir::PlaceRoot::Local(l) => self.f.locals[l.0 as usize].ty.clone(),
            ir::PlaceRoot::Param(i) => self.f.params[i as usize].ty.clone(),
            ir::PlaceRoot::Global(g) => match &self.m.global(g).kind {
                ir::GlobalKind::CBufferField { ty, .. }
                | ir::GlobalKind::Static { ty, .. }
                | ir::GlobalKind::Constant { ty, .. }
                | ir::GlobalKind::GroupShared { ty, .. } => ty.clone(),
                ir::GlobalKind::Resource { ty, .. } => Type::Resource(ty.clone()),
            },
        }
    }

    /// Resolves a place to its storage and the type it denotes.
    pub(super) fn place(&mut self, p: &ir::Place) -> R<(Loc, Type)> {
        let mut ty = self.root_type(p.root);
        // In buffer memory: whether the innermost struct field passed is `row_major`.
        let mut in_buffer = false;
        let mut field_row_major = false;
        let mut layout = Layout::Plain;
        let mut dyn_bound: Option<Value> = None;
        let mut texel_valid: Option<Value> = None;
        let storage = match p.root {
            ir::PlaceRoot::Local(l) => Some(self.locals[l.0 as usize]),
            ir::PlaceRoot::Param(i) => Some(self.params[i as usize]),
            ir::PlaceRoot::Global(_) => None,
        };
        let (mut addr, mut offset) = match (storage, p.root) {
            // Locals and parameters are stored alike.
            (Some(Storage::Var(v)), _) => {
                let comps = match p.path.as_slice() {
                    [] => None,
                    [ir::PlaceElem::Components(c)] => Some(c.clone()),
                    [ir::PlaceElem::Lane(ix)] => {
                        let i = self.expr(*ix)?;
                        let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
                        return Ok((Loc::VarLane(v, ty.clone(), i), Type::Scalar(k)));
                    }
                    _ => return invariant("path into a value variable"),
                };
                let var_ty = ty.clone();
                let rty = match &comps {
                    Some(c) => Type::vec(
                        var_ty.scalar_kind().unwrap_or(ScalarKind::Float),
                        c.len() as u8,
                    ),
                    None => var_ty.clone(),
                };
                return Ok((Loc::Var(v, var_ty, comps), rty));
            }
            (Some(Storage::Mem(s)), _) => (self.b.ins().stack_addr(PTR, s, 0), 0),
            (Some(Storage::Ptr(v)), _) => (v, 0),
            (None, ir::PlaceRoot::Local(_) | ir::PlaceRoot::Param(_)) => {
                return invariant("a local or parameter without storage")
            }
            (None, ir::PlaceRoot::Global(g)) => match &self.m.global(g).kind {
                ir::GlobalKind::CBufferField { slot, offset, .. } => {
                    let desc = self.resource_desc(*slot);
                    let data = self.b.ins().load(PTR, flags(), desc, rd::DATA);
                    (data, *offset as i32)
                }
                ir::GlobalKind::Resource {
                    slot,
                    ty: ir::ResourceType::Buffer { .. },
                } => {
                    // Buffer elements: the element count bounds the first index.
                    let desc = self.resource_desc(*slot);
                    let data = self.b.ins().load(PTR, flags(), desc, rd::DATA);
                    let count = self.b.ins().load(types::I32, flags(), desc, rd::WIDTH);
                    dyn_bound = Some(count);
                    (data, 0)
                }
                ir::GlobalKind::Static { offset, .. } => {
                    let base = self
                        .b
                        .ins()
                        .load(PTR, flags(), self.ctx, ctx_offsets::STATICS);
                    (base, *offset as i32)
                }
                ir::GlobalKind::Constant { offset, .. } => {
                    let Some(gv) = self.constants else {
                        return invariant("a constant without a constant block");
                    };
                    let base = self.b.ins().symbol_value(PTR, gv);
                    (base, *offset as i32)
                }
                ir::GlobalKind::GroupShared { offset, .. } => {
                    let base = self
                        .b
                        .ins()
                        .load(PTR, flags(), self.ctx, ctx_offsets::GROUPSHARED);
                    (base, *offset as i32)
                }
                ir::GlobalKind::Resource {
                    ty: ir::ResourceType::ByteAddress { .. },
                    ..
                } => {
                    // A word of a byte-address buffer (atomics), bounds-checked.
                    let Some(ir::PlaceElem::Byte(o)) = p.path.first() else {
                        return invariant("a byte-address buffer used as a memory place");
                    };
                    let o = self.expr(*o)?;
                    let (ptr, ok) = self.raw_address(g, o, 4)?;
                    texel_valid = Some(ok);
                    ty = Type::UINT;
                    (ptr, 0)
                }
                ir::GlobalKind::Resource {
                    ty: ir::ResourceType::RwTexture2D(..) | ir::ResourceType::Texture(_, _, _, true),
                    ..
                } => {
                    let Some(ir::PlaceElem::Texel(c)) = p.path.first() else {
                        return invariant("a texture used as a memory place without a texel");
                    };
                    let c = self.expr(*c)?;
                    let (addr, inb, texel) = self.texel(g, c)?;
                    texel_valid = Some(inb);
                    ty = texel;
                    (addr, 0)
                }
                ir::GlobalKind::Resource { .. } => {
                    return invariant("a resource used as a memory place")
                }
            },
        };
        let mut valid: Option<Value> = texel_valid;
        let mut comps = None;
        for e in &p.path {
            match e {
                ir::PlaceElem::Texel(_) | ir::PlaceElem::Byte(_) => {}
                ir::PlaceElem::Base(b) => ty = Type::Struct(*b),
                ir::PlaceElem::Field(i) => {
                    let Type::Struct(s) = ty else {
                        return invariant("field of a non-struct");
                    };
                    offset += self.m.field_offset(s, *i) as i32;
                    field_row_major = self.m.row_major_fields.contains(&(s.0, *i));
                    ty = self.m.struct_def(s).fields[*i as usize].1.clone();
                }
                ir::PlaceElem::Index(ix) | ir::PlaceElem::Lane(ix) if layout != Layout::Plain => {
                    // A row of a column-major matrix, or a lane of such a row.
                    let (elem, n, step) = match (&ty, layout) {
                        (Type::Matrix(k, r, c), Layout::Columns) => {
                            (Type::vec(*k, *c), *r as u32, k.size() as i64)
                        }
                        (Type::Vector(k, n), Layout::Strided(st)) => {
                            (Type::Scalar(*k), *n as u32, st as i64)
                        }
                        _ => return invariant("index into a column-major matrix"),
                    };
                    let i = self.expr(*ix)?;
                    let inb = self
                        .b
                        .ins()
                        .icmp_imm_s(IntCC::UnsignedLessThan, i, n as i64);
                    let zero = self.iconst(0);
                    let safe = self.b.ins().select(inb, i, zero);
                    let wide = self.b.ins().uextend(PTR, safe);
                    let scaled = self.b.ins().imul_imm_s(wide, step);
                    addr = self.b.ins().iadd(addr, scaled);
                    valid = Some(match valid {
                        Some(v) => self.b.ins().band(v, inb),
                        None => inb,
                    });
                    layout = match (&ty, layout) {
                        (Type::Matrix(k, r, _), Layout::Columns) => {
                            Layout::Strided(k.size() as i32 * *r as i32)
                        }
                        _ => Layout::Plain,
                    };
                    ty = elem;
                    continue;
                }
                ir::PlaceElem::Index(ix) | ir::PlaceElem::Lane(ix) => {
                    // A matrix in private memory is an array of its rows, a vector one of its
                    // components.
                    if matches!(ty, Type::Resource(ir::ResourceType::Buffer { .. })) {
                        in_buffer = true;
                    }
                    let (elem, n) = match ty {
                        Type::Array(elem, n) => (elem, n),
                        Type::Matrix(k, r, c) => (Box::new(Type::vec(k, c)), r as u32),
                        Type::Vector(k, n) => (Box::new(Type::Scalar(k)), n as u32),
                        Type::Resource(ir::ResourceType::Buffer { elem, .. }) => (elem, 0),
                        _ => return invariant("index of a non-array"),
                    };
                    let i = self.expr(*ix)?;
                    let inb = match dyn_bound.take() {
                        Some(count) => self.b.ins().icmp(IntCC::UnsignedLessThan, i, count),
                        None => self
                            .b
                            .ins()
                            .icmp_imm_s(IntCC::UnsignedLessThan, i, n as i64),
                    };
                    let zero = self.iconst(0);
                    let safe = self.b.ins().select(inb, i, zero);
                    let wide = self.b.ins().uextend(PTR, safe);
                    let scaled = self.b.ins().imul_imm_s(wide, self.m.size_of(&elem) as i64);
                    addr = self.b.ins().iadd(addr, scaled);
                    valid = Some(match valid {
                        Some(v) => self.b.ins().band(v, inb),
                        None => inb,
                    });
                    ty = *elem;
                }
                ir::PlaceElem::Components(c) => {
                    let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
                    comps = Some(c.clone());
                    ty = Type::vec(k, c.len() as u8);
                }
            }
            // A matrix reached in buffer memory is column-major unless its field says
            // `row_major`.
            if in_buffer && layout == Layout::Plain && !field_row_major {
                if let Type::Matrix(..) = ty {
                    layout = Layout::Columns;
                }
            }
        }
        Ok((
            Loc::Mem {
                addr,
                offset,
                valid,
                comps,
                layout,
            },
            ty,
        ))
    }

    pub(super) fn read(&mut self, p: &ir::Place) -> R<Value> {
        let (loc, ty) = self.place(p)?;
        if let (
            Type::Matrix(k, r, c),
            Loc::Mem {
                addr,
                offset,
                valid,
                layout: Layout::Columns,
                ..
            },
        ) = (&ty, &loc)
        {
            // Column-major in the buffer, row-major as a value.
            let (k, r, c, a, o, v) = (*k, *r, *c, *addr, *offset, *valid);
            let dst = self.mat_slot(k, r, c);
            if v.is_some() {
                self.zero_bytes(dst, 0, k.size() * r as u32 * c as u32);
            }
            self.guarded(v, |g| {
                g.transpose_copy(dst, 0, a, o, k, r, c, false);
                Ok(())
            })?;
            return Ok(dst);
        }
        if let (
            Type::Matrix(k, r, c),
            Loc::Mem {
                addr,
                offset,
                valid,
                ..
            },
        ) = (&ty, &loc)
        {
            let (k, r, c) = (*k, *r, *c);
            let row_major = match p.root {
                ir::PlaceRoot::Global(g) => match self.m.global(g).kind {
                    ir::GlobalKind::CBufferField { row_major, .. } => Some(row_major),
                    _ => None,
                },
                _ => None,
            };
            let size = k.size() * r as u32 * c as u32;
            let s = self.slot(size);
            let dst = self.b.ins().stack_addr(PTR, s, 0);
            if let Some(row_major) = row_major {
                // Constant-buffer packing: one 16-byte register per row or column.
                for i in 0..r {
                    for j in 0..c {
                        let o = if row_major {
                            i as i32 * 16 + j as i32 * 4
                        } else {
                            j as i32 * 16 + i as i32 * 4
                        };
                        let v = self
                            .b
                            .ins()
                            .load(Self::mem_scalar(k), flags(), *addr, offset + o);
                        self.b
                            .ins()
                            .store(flags(), v, dst, (i as i32 * c as i32 + j as i32) * 4);
                    }
                }
            } else {
                if valid.is_some() {
                    self.zero_bytes(dst, 0, size);
                }
                let (a, o) = (*addr, *offset);
                self.guarded(*valid, |g| {
                    g.copy_bytes(dst, 0, a, o, size);
                    Ok(())
                })?;
            }
            return Ok(dst);
        }
        match loc {
            Loc::Var(v, var_ty, comps) => {
                let val = self.b.use_var(v);
                match comps {
                    None => Ok(val),
                    Some(c) => Ok(self.swizzle(val, &var_ty, &c)),
                }
            }
            Loc::VarLane(v, var_ty, i) => {
                // Past the last component: 0.
                let val = self.b.use_var(v);
                let mut r = self.zero(&ty)?;
                for j in 0..var_ty.components().unwrap_or(1) {
                    let l = self.lane(val, &var_ty, j);
                    let hit = self.b.ins().icmp_imm_s(IntCC::Equal, i, j as i64);
                    r = self.b.ins().select(hit, l, r);
                }
                Ok(r)
            }
            Loc::Mem {
                addr,
                offset,
                valid,
                comps,
                layout,
            } => {
                let val = match (comps, layout) {
                    (comps, Layout::Strided(st)) => {
                        // A row of a column-major matrix: lanes `st` apart.
                        let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
                        let idx: Vec<u8> = match comps {
                            Some(c) => c,
                            None => (0..ty.components().unwrap_or(1)).collect(),
                        };
                        let lanes: Vec<Value> = idx
                            .iter()
                            .map(|i| self.load_scalar(k, addr, offset + st * *i as i32))
                            .collect();
                        self.build(k, &lanes)
                    }
                    (None, _) => self.load_value(&ty, addr, offset)?,
                    (Some(c), _) => {
                        let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
                        let w = k.size() as i32;
                        let lanes: Vec<Value> = c
                            .iter()
                            .map(|i| self.load_scalar(k, addr, offset + w * *i as i32))
                            .collect();
                        self.build(k, &lanes)
                    }
                };
                match valid {
                    None => Ok(val),
                    Some(ok) => {
                        let z = self.zero(&ty)?;
                        Ok(self.b.ins().select(ok, val, z))
                    }
                }
            }
        }
    }

    pub(super) fn write(&mut self, p: &ir::Place, v: Value) -> R<()> {
        let (loc, ty) = self.place(p)?;
        if let (
            Type::Matrix(k, r, c),
            Loc::Mem {
                addr,
                offset,
                valid,
                layout: Layout::Columns,
                ..
            },
        ) = (&ty, &loc)
        {
            let (k, r, c, a, o) = (*k, *r, *c, *addr, *offset);
            return self.guarded(*valid, |g| {
                g.transpose_copy(a, o, v, 0, k, r, c, true);
                Ok(())
            });
        }
        if let (
            Type::Matrix(..),
            Loc::Mem {
                addr,
                offset,
                valid,
                ..
            },
        ) = (&ty, &loc)
        {
            let size = self.m.size_of(&ty);
            let (a, o) = (*addr, *offset);
            return self.guarded(*valid, |g| {
                g.copy_bytes(a, o, v, 0, size);
                Ok(())
            });
        }
        match loc {
            Loc::VarLane(var, var_ty, i) => {
                // Past the last component: dropped.
                let mut cur = self.b.use_var(var);
                let k = var_ty.scalar_kind().unwrap_or(ScalarKind::Float);
                let l = if k == ScalarKind::Bool {
                    self.b.ins().uextend(types::I32, v)
                } else {
                    v
                };
                for j in 0..var_ty.components().unwrap_or(1) {
                    let ins = self.b.ins().insertlane(cur, l, j);
                    let hit = self.b.ins().icmp_imm_s(IntCC::Equal, i, j as i64);
                    cur = self.b.ins().select(hit, ins, cur);
                }
                self.b.def_var(var, cur);
                Ok(())
            }
            Loc::Var(var, var_ty, comps) => {
                match comps {
                    None => self.b.def_var(var, v),
                    Some(c) => {
                        let mut cur = self.b.use_var(var);
                        let k = var_ty.scalar_kind().unwrap_or(ScalarKind::Float);
                        for (j, ci) in c.iter().enumerate() {
                            let mut l = self.lane(v, &ty, j as u8);
                            if k == ScalarKind::Bool {
                                l = self.b.ins().uextend(types::I32, l);
                            }
                            cur = self.b.ins().insertlane(cur, l, *ci);
                        }
                        self.b.def_var(var, cur);
                    }
                }
                Ok(())
            }
            Loc::Mem {
                addr,
                offset,
                valid,
                comps,
                layout: Layout::Strided(st),
            } => self.guarded(valid, |g| {
                let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
                let idx: Vec<u8> = match comps {
                    Some(c) => c,
                    None => (0..ty.components().unwrap_or(1)).collect(),
                };
                for (j, ci) in idx.iter().enumerate() {
                    let l = g.lane(v, &ty, j as u8);
                    g.store_scalar(k, l, addr, offset + st * *ci as i32);
                }
                Ok(())
            }),
            Loc::Mem {
                addr,
                offset,
                valid,
                comps,
                ..
            } => self.guarded(valid, |g| match comps {
                None => g.store_value(&ty, v, addr, offset),
                Some(c) => {
                    let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
                    let w = k.size() as i32;
                    for (j, ci) in c.iter().enumerate() {
                        let l = g.lane(v, &ty, j as u8);
                        g.store_scalar(k, l, addr, offset + w * *ci as i32);
                    }
                    Ok(())
                }
            }),
        }
    }

    /// The address of an aggregate place (struct or array in memory).
    pub(super) fn address(&mut self, p: &ir::Place) -> R<(Value, i32, Option<Value>, Type)> {
        let (loc, ty) = self.place(p)?;
        match loc {
            Loc::Mem {
                addr,
                offset,
                valid,
                comps: None,
                ..
            } => Ok((addr, offset, valid, ty)),
            _ => invariant("address of a value place"),
        }
    }

    pub(super) fn swizzle(&mut self, v: Value, t: &Type, pat: &[u8]) -> Value {
        let k = t.scalar_kind().unwrap_or(ScalarKind::Float);
        if t.components() == Some(1) {
            let lanes = vec![v; pat.len()];
            return self.build(k, &lanes);
        }
        if let (Type::Vector(vk, _), true) = (t, pat.len() > 1) {
            if !vk.is_64bit() {
                // 32-bit lanes in a register: no lane past a vector's length is ever read,
                // so a prefix (`.xy` of a vector) is the vector itself, and any other pattern
                // one shuffle (lanes past the pattern repeat its first, as `build` leaves them).
                if pat.iter().enumerate().all(|(i, &p)| p as usize == i) {
                    return v;
                }
                let bytes: Vec<u8> = (0..4)
                    .flat_map(|i| {
                        let lane = pat.get(i).copied().unwrap_or(pat[0]);
                        (0..4).map(move |b| 4 * lane + b)
                    })
                    .collect();
                let mask = self
                    .b
                    .func
                    .dfg
                    .immediates
                    .push(cl::ConstantData::from(bytes));
                let vt = self.b.func.dfg.value_type(v);
                let x = self.bitcast_to(v, types::I8X16);
                let y = self.b.ins().shuffle(x, x, mask);
                return self.bitcast_to(y, vt);
            }
        }
        let lanes: Vec<Value> = pat.iter().map(|i| self.lane(v, t, *i)).collect();
        self.build(k, &lanes)
    }
}
