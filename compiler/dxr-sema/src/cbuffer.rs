//! Constant buffers, `packoffset`, register assignment, binding slots and DXR subobjects.

use super::*;

impl<'a> Sema<'a> {
    pub(super) fn alloc_slot(&mut self) -> u32 {
        let s = self.next_slot;
        self.next_slot += 1;
        s
    }

    pub(super) fn declare_cbuffer(&mut self, cb: &ast::CBufferDecl) {
        let mut members = Vec::new();
        for f in &cb.fields {
            for d in &f.declarators {
                self.no_bitfield(d);
            }
            let Some(ty) = self.resolve_type(&f.ty) else {
                continue;
            };
            let row_major = self.row_major(&f.modifiers);
            for d in &f.declarators {
                let Some(ty) = self.array_type(ty.clone(), d) else {
                    continue;
                };
                let pack = d.packoffset.as_ref().and_then(|p| self.packoffset(p));
                members.push(CBufferMember {
                    name: d.name.clone(),
                    ty,
                    span: f.ty.span,
                    row_major,
                    pack,
                });
            }
        }
        let slot = self.add_cbuffer(cb.name.name.clone(), members);
        self.record_register(slot, &cb.register);
    }

    /// `TriangleHitGroup G = { "AnyHit", "ClosestHit" };` and the other DXR subobjects:
    /// recorded for the pipeline (hit groups, shader and pipeline configs), their shape checked.
    pub(super) fn declare_subobject(&mut self, v: &ast::VarDecl) {
        let kind = v.ty.name.name.clone();
        for d in &v.declarators {
            let mut args = Vec::new();
            let items: Vec<&ast::Expr> = match &d.init {
                Some(ast::Expr {
                    kind: ast::ExprKind::InitList(items),
                    ..
                }) => items.iter().collect(),
                Some(e) => vec![e],
                None => Vec::new(),
            };
            let mut ok = true;
            for e in items {
                match &e.kind {
                    ast::ExprKind::Str(s) => args.push(dxr_abi::SubobjectArg::Str(s.clone())),
                    _ => match self.const_i64(e) {
                        Some(i) => args.push(dxr_abi::SubobjectArg::Int(i)),
                        None => ok = false,
                    },
                }
            }
            let strs = args
                .iter()
                .filter(|a| matches!(a, dxr_abi::SubobjectArg::Str(_)))
                .count();
            let want: Option<(usize, bool)> = match kind.as_str() {
                "TriangleHitGroup" => Some((2, true)),
                "ProceduralPrimitiveHitGroup" => Some((3, true)),
                "RaytracingShaderConfig" => Some((2, false)),
                "RaytracingPipelineConfig" => Some((1, false)),
                "RaytracingPipelineConfig1" => Some((2, false)),
                _ => None,
            };
            if let (true, Some((n, strings))) = (ok, want) {
                if args.len() != n || (strings && strs != n) || (!strings && strs != 0) {
                    let what = match (strings, n) {
                        (true, _) => "strings",
                        (false, 1) => "integer",
                        (false, _) => "integers",
                    };
                    self.error(
                        Diagnostic::error("E0247", d.span, format!("a `{kind}` takes {n} {what}"))
                            .with_label(format!("{} given", args.len())),
                    );
                    ok = false;
                }
            }
            if ok {
                self.subobject_spans.insert(d.name.name.clone(), d.span);
                self.module.subobjects.push(dxr_abi::Subobject {
                    kind: kind.clone(),
                    name: d.name.name.clone(),
                    args,
                });
            }
        }
    }

    /// `ConstantBuffer<S> cb;`: a constant buffer whose members are read as `cb.member`.
    pub(super) fn declare_constant_buffer(&mut self, v: &'a ast::VarDecl) {
        let sty = match v.ty.args.as_slice() {
            [ast::TemplateArg::Type(t)] => self.resolve_type(t),
            // An undeclared name parses as an expression: report it as the unknown type it is.
            [ast::TemplateArg::Expr(ast::Expr {
                kind: ast::ExprKind::Ident(name),
                span,
            })] => self.resolve_type(&ast::TypeRef {
                name: name.clone(),
                args: Vec::new(),
                span: *span,
            }),
            _ => {
                self.error(
                    Diagnostic::error("E0210", v.ty.span, "`ConstantBuffer` takes one struct type")
                        .with_label("expected ConstantBuffer<Struct>"),
                );
                None
            }
        };
        let Some(ir::Type::Struct(sid)) = sty else {
            if sty.is_some() {
                self.error(
                    Diagnostic::error(
                        "E0210",
                        v.ty.span,
                        "`ConstantBuffer<T>` needs a struct type",
                    )
                    .with_label("not a struct"),
                );
            }
            for d in &v.declarators {
                let n = self.qualify(&d.name.name);
                self.globals.insert(
                    n,
                    GlobalName::Global(ir::GlobalId(u32::MAX), ir::Type::Void),
                );
            }
            return;
        };
        let def = self.module.struct_def(sid).clone();
        for d in &v.declarators {
            let members = def
                .fields
                .iter()
                .map(|(n, t)| {
                    let ident = ast::Ident {
                        name: format!("{}.{n}", d.name.name),
                        span: d.name.span,
                    };
                    CBufferMember {
                        name: ident,
                        ty: t.clone(),
                        span: v.ty.span,
                        row_major: self.pack_row_major,
                        pack: None,
                    }
                })
                .collect();
            let slot = self.add_cbuffer(d.name.name.clone(), members);
            self.record_register(slot, &d.register);
            self.define_global(&d.name, GlobalName::View(sid));
        }
    }

    /// `packoffset(cN.comp)` → a byte offset.
    pub(super) fn packoffset(&mut self, p: &ast::PackOffsetSpec) -> Option<(u32, Span)> {
        let reg = p
            .register
            .name
            .strip_prefix(['c', 'C'])
            .and_then(|n| n.parse::<u32>().ok());
        let comp = match p.component.as_ref().map(|c| c.name.as_str()) {
            None => Some(0),
            Some(c) => ["x", "y", "z", "w"]
                .iter()
                .position(|x| *x == c)
                .or_else(|| ["r", "g", "b", "a"].iter().position(|x| *x == c))
                .map(|i| i as u32 * 4),
        };
        match (reg, comp) {
            (Some(r), Some(c)) => Some((r * 16 + c, p.span)),
            _ => {
                self.error(
                    Diagnostic::error("E0245", p.span, "malformed `packoffset`")
                        .with_label("expected packoffset(cN) or packoffset(cN.x|y|z|w)"),
                );
                None
            }
        }
    }

    pub(super) fn add_cbuffer(&mut self, name: String, members: Vec<CBufferMember>) -> u32 {
        let slot = self.alloc_slot();
        let mut offset = 0u32;
        let mut fields = Vec::new();
        let mut taken: Vec<(u32, u32, String)> = Vec::new();
        // The first member that ends past the limit.
        let mut over: Option<Span> = None;
        for CBufferMember {
            name: ident,
            ty,
            span: tspan,
            row_major,
            pack,
        } in members
        {
            if self.module.contains_64bit_matrix(&ty) {
                self.error(
                    Diagnostic::error(
                        "E0211",
                        tspan,
                        format!(
                            "`{}`: 64-bit matrices in constant buffers are not supported yet",
                            self.module.type_name(&ty)
                        ),
                    )
                    .with_label("64-bit matrix member")
                    .with_note(
                        "64-bit scalars and vectors are supported here; use an array of vectors",
                    ),
                );
                continue;
            }
            let Some((size, align_row)) = self.module.cbuffer_size(&ty, row_major) else {
                self.error(
                    Diagnostic::error(
                        "E0205",
                        tspan,
                        format!(
                            "`{}` cannot be a constant buffer member: only numeric scalars, vectors, matrices, and arrays and structs of them",
                            self.module.type_name(&ty)
                        ),
                    )
                    .with_label("unsupported member type"),
                );
                continue;
            };
            offset = match pack {
                Some((o, span)) => {
                    if (o % 16 != 0 && align_row) || (!align_row && o % 16 + size > 16) {
                        self.error(
                            Diagnostic::error(
                                "E0245",
                                span,
                                format!(
                                    "`{}` does not fit at this packoffset: it would straddle a 16-byte register",
                                    ident.name
                                ),
                            )
                            .with_label("misaligned"),
                        );
                    }
                    o
                }
                None => ir::cbuffer_place(
                    offset.next_multiple_of(ir::cbuffer_align(&ty)),
                    size,
                    align_row,
                ),
            };
            if let Some((_, _, other)) = taken
                .iter()
                .find(|(o, s, _)| offset < o + s && *o < offset + size)
            {
                self.error(
                    Diagnostic::error(
                        "E0245",
                        ident.span,
                        format!("`{}` overlaps `{other}` in the constant buffer", ident.name),
                    )
                    .with_label("overlapping packoffset"),
                );
            }
            taken.push((offset, size, ident.name.clone()));
            if offset as u64 + size as u64 > MAX_CBUFFER_BYTES as u64 && over.is_none() {
                over = Some(tspan);
            }
            let g = ir::GlobalId(self.module.globals.len() as u32);
            self.module.globals.push(ir::Global {
                name: ident.name.clone(),
                kind: ir::GlobalKind::CBufferField {
                    slot,
                    offset,
                    ty: ty.clone(),
                    row_major,
                },
            });
            self.define_global(&ident, GlobalName::Global(g, ty));
            fields.push(g);
            offset += size;
        }
        let end = taken.iter().map(|(o, s, _)| o + s).max().unwrap_or(0);
        if end > MAX_CBUFFER_BYTES {
            // D3D12's limit (4096 registers of 16 bytes); it also keeps every field read
            // through an unbound constant buffer inside the runtime's zero page.
            let span = over.unwrap_or_default();
            self.error(
                Diagnostic::error(
                    "E0256",
                    span,
                    format!(
                        "constant buffer `{name}` is {end} bytes; a constant buffer holds at \
                         most {MAX_CBUFFER_BYTES} (4096 registers of 16 bytes)"
                    ),
                )
                .with_label("this member ends past 64 KiB"),
            );
        }
        self.module.cbuffers.push(ir::CBuffer {
            name,
            slot,
            size: end.div_ceil(16) * 16,
            fields,
        });
        slot
    }

    /// Records `register(xN[, spaceM])` for a binding slot.
    pub(super) fn record_register(&mut self, slot: u32, r: &Option<ast::RegisterSpec>) {
        let Some(r) = r else { return };
        let s = r.slot.name.as_str();
        let parsed = s
            .chars()
            .next()
            .filter(|c| "tubsTUBS".contains(*c))
            .and_then(|c| {
                s[1..]
                    .parse::<u32>()
                    .ok()
                    .map(|i| (c.to_ascii_lowercase(), i))
            });
        let space = match &r.space {
            None => Some(0),
            Some(sp) => sp
                .name
                .strip_prefix("space")
                .and_then(|n| n.parse::<u32>().ok()),
        };
        match (parsed, space) {
            (Some((class, index)), Some(space)) => {
                self.module.registers.push((
                    slot,
                    dxr_abi::Register {
                        class,
                        index,
                        space,
                    },
                ));
            }
            _ => self.error(
                Diagnostic::error(
                    "E0244",
                    r.span,
                    "malformed register: expected `register(t0)` or `register(u1, space2)`",
                )
                .with_label("not a register"),
            ),
        }
    }

    /// How many binding slots the module has (all declared before any body is lowered).
    pub(crate) fn binding_slots(&self) -> u32 {
        self.next_slot
    }
}

/// D3D12's largest constant buffer: 4096 registers of 16 bytes.
pub(crate) const MAX_CBUFFER_BYTES: u32 = 65536;
