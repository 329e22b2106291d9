//! Resources as values: elements of resource arrays, resources in locals and structs.

use super::*;

impl Sema<'_> {
    /// Lowers `e` with the statements its evaluation needs collected in a block of their own
    /// (for operands that HLSL 2021 evaluates only conditionally).
    /// `place = value` for a place of resource type (a struct field or local): stores which
    /// binding `value` is (`ResourceSlot`), or copies another such place.
    pub(crate) fn store_resource(
        &mut self,
        cx: &mut FnCx,
        place: ir::Place,
        ty: &Type,
        value: &ast::Expr,
    ) -> Val {
        // `Texture2D t = ResourceDescriptorHeap[i];` (SM 6.6): element i of the heap seen as
        // this variable's resource type.
        if let ast::ExprKind::Index(base, index) = &value.kind {
            if let (ast::ExprKind::Ident(heap), Type::Resource(rt)) = (&base.kind, ty) {
                let is_heap = matches!(
                    heap.name.as_str(),
                    "ResourceDescriptorHeap" | "SamplerDescriptorHeap"
                );
                if is_heap {
                    let Some(array) = self.heap_array(&heap.name, rt, heap.span) else {
                        return Val::Poison;
                    };
                    let e = ast::Expr {
                        kind: ast::ExprKind::Index(
                            Box::new(ast::Expr {
                                kind: ast::ExprKind::Ident(array),
                                span: base.span,
                            }),
                            index.clone(),
                        ),
                        span: value.span,
                    };
                    return self.store_resource(cx, place, ty, &e);
                }
            }
        }
        let v = self.expr(cx, value);
        let (q, vt) = match v {
            Val::Place(q, vt @ Type::Resource(_)) => (q, vt),
            Val::Poison => return Val::Poison,
            _ => {
                self.error(
                    Diagnostic::error(
                        "E0220",
                        value.span,
                        format!("expected a `{}` resource", self.type_str(ty)),
                    )
                    .with_label("not a resource"),
                );
                return Val::Poison;
            }
        };
        if &vt != ty {
            self.error(
                Diagnostic::error(
                    "E0220",
                    value.span,
                    format!(
                        "mismatched types: expected `{}`, found `{}`",
                        self.type_str(ty),
                        self.type_str(&vt)
                    ),
                )
                .with_label(format!("expected `{}`", self.type_str(ty))),
            );
            return Val::Poison;
        }
        let slot = match (q.root, q.path.is_empty()) {
            (ir::PlaceRoot::Global(g), true) => {
                cx.push(ExprKind::ResourceSlot(g), Type::UINT, value.span)
            }
            _ => cx.push(ExprKind::Load(q), Type::UINT, value.span),
        };
        let pc = cx.clone_place(&place);
        cx.emit(ir::Stmt::Store(place, slot), value.span);
        Val::Place(pc, ty.clone())
    }

    /// A resource held in memory (a struct field or local) as a resource global: an alias that
    /// a `BindResource` points at the binding it names (null when it names none). Bindings
    /// themselves pass through.
    pub(crate) fn materialize_resource(
        &mut self,
        cx: &mut FnCx,
        p: ir::Place,
        rt: &ir::ResourceType,
        span: Span,
    ) -> ir::GlobalId {
        if let (ir::PlaceRoot::Global(g), true) = (p.root, p.path.is_empty()) {
            return g;
        }
        let stored = cx.push(ExprKind::Load(p), Type::UINT, span);
        let one = cx.push(ExprKind::Literal(ir::Literal::Uint(1)), Type::UINT, span);
        let index = cx.push(
            ExprKind::Binary(ir::BinaryOp::Sub, stored, one),
            Type::UINT,
            span,
        );
        let count = self.binding_slots();
        self.bind_alias(
            cx,
            "(resource in memory)".into(),
            rt,
            (0, count),
            index,
            span,
        )
    }

    /// A resource global whose binding slot is chosen at run time: `first + index` among
    /// `count` slots (out of range: the null descriptor), bound when the statement runs.
    pub(super) fn bind_alias(
        &mut self,
        cx: &mut FnCx,
        name: String,
        rt: &ir::ResourceType,
        (first, count): (u32, u32),
        index: ExprId,
        span: Span,
    ) -> ir::GlobalId {
        let alias = dxr_abi::RESOURCE_ALIAS_BIT | self.next_alias;
        self.next_alias += 1;
        let g = ir::GlobalId(self.module.globals.len() as u32);
        self.module.globals.push(ir::Global {
            name,
            kind: ir::GlobalKind::Resource {
                slot: alias,
                ty: rt.clone(),
            },
        });
        cx.emit(
            ir::Stmt::BindResource {
                alias,
                first,
                count,
                index,
            },
            span,
        );
        g
    }

    /// `textures[2]`: the element's own binding; `textures[i]`: an alias bound at run time.
    /// An unbounded array's size comes from the run, so a constant index past it is not an
    /// error there: it selects the null descriptor like a run-time one.
    pub(super) fn resource_element(
        &mut self,
        cx: &mut FnCx,
        id: &ast::Ident,
        ids: &[ir::GlobalId],
        ty: Type,
        unbounded: bool,
        index: &ast::Expr,
    ) -> Val {
        let errors = self.diags.len();
        let i = self
            .const_i64(index)
            .filter(|i| !unbounded || usize::try_from(*i).is_ok_and(|i| i < ids.len()));
        let Some(i) = i else {
            // A run-time index: an alias global that a BindResource points at the element
            // (out of range: the null descriptor, so reads give 0 and writes are dropped).
            self.diags.truncate(errors);
            let Some(iv) = self
                .value(cx, index)
                .and_then(|v| self.coerce(cx, v, &Type::UINT, index.span))
            else {
                return Val::Poison;
            };
            let first = match ids.first().map(|g| &self.module.global(*g).kind) {
                Some(ir::GlobalKind::Resource { slot, .. }) => *slot,
                // An unbounded array with no descriptors: every index is out of range.
                None => 0,
                _ => return Val::Poison,
            };
            let Type::Resource(rt) = &ty else {
                return Val::Poison;
            };
            let name = format!("{}[…]", id.name);
            let count = ids.len() as u32;
            let g = self.bind_alias(cx, name, rt, (first, count), iv, index.span);
            return Val::Place(ir::Place::root(ir::PlaceRoot::Global(g)), ty);
        };
        match usize::try_from(i).ok().and_then(|i| ids.get(i)) {
            Some(g) => Val::Place(ir::Place::root(ir::PlaceRoot::Global(*g)), ty),
            None => {
                self.error(
                    Diagnostic::error(
                        "E0231",
                        index.span,
                        format!(
                            "index {i} is outside `{}` ({} elements)",
                            id.name,
                            ids.len()
                        ),
                    )
                    .with_label("out of range"),
                );
                Val::Poison
            }
        }
    }

    /// The hidden resource array through which `heap` (`ResourceDescriptorHeap` or
    /// `SamplerDescriptorHeap`) is read as `rt`: one per resource type, its elements the
    /// bindings `ResourceDescriptorHeap[i]` (the run's `[resource_arrays]` size, or the highest
    /// index its keys name + 1). `None` when `heap` is not a heap name.
    pub(crate) fn heap_array(
        &mut self,
        heap: &str,
        rt: &ir::ResourceType,
        span: Span,
    ) -> Option<ast::Ident> {
        let sampler = match heap {
            "ResourceDescriptorHeap" => false,
            "SamplerDescriptorHeap" => true,
            _ => return None,
        };
        if sampler != matches!(rt, ir::ResourceType::Sampler) {
            self.error(
                Diagnostic::error(
                    "E0220",
                    span,
                    if sampler {
                        format!(
                            "`SamplerDescriptorHeap` holds samplers, not `{}`",
                            self.type_str(&Type::Resource(rt.clone()))
                        )
                    } else {
                        "samplers come from `SamplerDescriptorHeap`, not `ResourceDescriptorHeap`"
                            .to_string()
                    },
                )
                .with_label("wrong descriptor heap"),
            );
            return None;
        }
        let ty = Type::Resource(rt.clone());
        // `$` keeps the name out of HLSL's reach.
        let name = format!("${heap}<{}>", self.type_str(&ty));
        let ident = ast::Ident {
            name: name.clone(),
            span,
        };
        if self.globals.contains_key(&name) {
            return Some(ident);
        }
        let n = self.array_sizes.get(heap).copied().unwrap_or(0);
        let n = n.min(crate::declare::MAX_RESOURCE_ARRAY);
        let mut ids = Vec::new();
        for i in 0..n {
            let slot = self.alloc_slot();
            let g = ir::GlobalId(self.module.globals.len() as u32);
            self.module.globals.push(ir::Global {
                name: format!("{heap}[{i}]"),
                kind: ir::GlobalKind::Resource {
                    slot,
                    ty: rt.clone(),
                },
            });
            ids.push(g);
        }
        // At module scope, whatever namespace the use is in.
        self.globals
            .insert(name, GlobalName::ResourceArray(ids, ty, true));
        Some(ident)
    }
}
