//! Assignment, members, swizzles, indexing and bitfields: expressions that name storage.

use super::*;

/// `_m01` (zero-based) or `_12` (one-based) → (row, column).
pub(super) fn matrix_element(name: &str) -> Option<(u8, u8)> {
    let b = name.as_bytes();
    let digit = |c: u8| c.is_ascii_digit().then(|| c - b'0');
    match b {
        [b'_', b'm', r, c] => Some((digit(*r)?, digit(*c)?)),
        [b'_', r, c] => Some((digit(*r)?.checked_sub(1)?, digit(*c)?.checked_sub(1)?)),
        _ => None,
    }
}

/// `_m00_m11…` or `_11_22…`: one to four elements in one numbering style.
pub(super) fn matrix_elements(name: &str) -> Option<Vec<(u8, u8)>> {
    let zero_based = name.starts_with("_m");
    let parts: Vec<&str> = name.split('_').skip(1).collect();
    if parts.is_empty() || parts.len() > 4 || !name.starts_with('_') {
        return None;
    }
    parts
        .iter()
        .map(|p| {
            if p.starts_with('m') != zero_based {
                return None;
            }
            matrix_element(&format!("_{p}"))
        })
        .collect()
}

pub(super) fn swizzle_pattern(name: &str) -> Option<Vec<u8>> {
    if name.is_empty() || name.len() > 4 {
        return None;
    }
    let xyzw: Option<Vec<u8>> = name
        .chars()
        .map(|c| "xyzw".find(c).map(|i| i as u8))
        .collect();
    xyzw.or_else(|| {
        name.chars()
            .map(|c| "rgba".find(c).map(|i| i as u8))
            .collect()
    })
}

impl Sema<'_> {
    /// Whether a place may be written; reports when not.
    /// [`Self::writable`] without its diagnostics.
    pub(crate) fn writable_quietly(&mut self, p: &ir::Place) -> bool {
        let n = self.diags.len();
        let ok = self.writable(p, Span::default());
        self.diags.truncate(n);
        ok
    }

    pub(crate) fn writable(&mut self, p: &ir::Place, span: Span) -> bool {
        if let ir::PlaceRoot::Global(g) = p.root {
            let gl = self.module.global(g).clone();
            let msg = match &gl.kind {
                ir::GlobalKind::Resource {
                    ty: ir::ResourceType::Buffer { writable: true, .. },
                    ..
                } => None,
                ir::GlobalKind::Resource {
                    ty: ir::ResourceType::RwTexture2D(..) | ir::ResourceType::Texture(_, _, _, true),
                    ..
                } if matches!(p.path.first(), Some(ir::PlaceElem::Texel(_))) => None,
                ir::GlobalKind::Resource { ty, .. } => Some(format!(
                    "cannot write to `{}`: a `{}` is read-only",
                    gl.name,
                    self.type_str(&Type::Resource(ty.clone()))
                )),
                ir::GlobalKind::CBufferField { .. } => Some(format!(
                    "cannot assign to `{}`: constant-buffer members are read-only",
                    gl.name
                )),
                ir::GlobalKind::Constant { .. } => Some(format!(
                    "cannot assign to `{}`: it is `static const`",
                    gl.name
                )),
                ir::GlobalKind::Static { .. } if self.const_statics.contains(&g) => Some(format!(
                    "cannot assign to `{}`: it is `static const`",
                    gl.name
                )),
                ir::GlobalKind::Static { .. } | ir::GlobalKind::GroupShared { .. } => None,
            };
            if let Some(msg) = msg {
                self.error(Diagnostic::error("E0206", span, msg).with_label("read-only"));
                return false;
            }
        }
        for e in &p.path {
            if let ir::PlaceElem::Components(c) = e {
                let mut seen = [false; 4];
                for &i in c {
                    if seen[i as usize] {
                        self.error(
                            Diagnostic::error(
                                "E0225",
                                span,
                                "a write mask may name each component only once",
                            )
                            .with_label("repeated component"),
                        );
                        return false;
                    }
                    seen[i as usize] = true;
                }
            }
        }
        true
    }

    /// `m._m00_m11 = v` (and `op=`): one store per named element, from a vector of as many
    /// components.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn assign_matrix_elements(
        &mut self,
        cx: &mut FnCx,
        op: Option<ir::BinaryOp>,
        base: &ast::Expr,
        name: &ast::Ident,
        elems: Vec<(u8, u8)>,
        lhs: &ast::Expr,
        rhs: &ast::Expr,
        span: Span,
    ) -> Val {
        let Val::Place(p, Type::Matrix(k, r, c)) = self.expr(cx, base) else {
            let _ = self.expr(cx, rhs);
            self.error(
                Diagnostic::error(
                    "E0226",
                    lhs.span,
                    format!(
                        "`{}` writes matrix elements: the left side must be a matrix variable",
                        name.name
                    ),
                )
                .with_label("not a matrix variable"),
            );
            return Val::Poison;
        };
        if elems.iter().any(|(i, j)| *i >= r || *j >= c) {
            let _ = self.expr(cx, rhs);
            self.error(
                Diagnostic::error(
                    "E0224",
                    name.span,
                    format!("invalid matrix member `{}`", name.name),
                )
                .with_label("element outside the matrix"),
            );
            return Val::Poison;
        }
        let mut seen = std::collections::HashSet::new();
        if !elems.iter().all(|e| seen.insert(*e)) {
            let _ = self.expr(cx, rhs);
            self.error(
                Diagnostic::error(
                    "E0225",
                    name.span,
                    "a write mask may name each component only once",
                )
                .with_label("repeated element"),
            );
            return Val::Poison;
        }
        if !self.writable(&p, lhs.span) {
            let _ = self.expr(cx, rhs);
            return Val::Poison;
        }
        let vt = Type::vec(k, elems.len() as u8);
        let element = |cx: &mut FnCx, p: &ir::Place, (row, col): (u8, u8)| {
            let mut q = cx.clone_place(p);
            let ri = cx.push(
                ExprKind::Literal(ir::Literal::Uint(row as u32)),
                Type::UINT,
                span,
            );
            q.path.push(ir::PlaceElem::Index(ri));
            if c > 1 {
                q.path.push(ir::PlaceElem::Components(vec![col]));
            }
            q
        };
        let Some(v) = self
            .value(cx, rhs)
            .and_then(|v| self.coerce(cx, v, &vt, rhs.span))
        else {
            return Val::Poison;
        };
        let v = match op {
            None => v,
            Some(op) => {
                let parts: Vec<ExprId> = elems
                    .iter()
                    .map(|e| {
                        let q = element(cx, &p, *e);
                        cx.push(ExprKind::Load(q), Type::Scalar(k), span)
                    })
                    .collect();
                let cur = cx.push(ExprKind::Compose(parts), vt.clone(), span);
                match self.binary(cx, op, (cur, vt.clone()), (v, vt.clone()), span) {
                    Some((r, rt)) => match self.coerce(cx, (r, rt), &vt, span) {
                        Some(r) => r,
                        None => return Val::Poison,
                    },
                    None => return Val::Poison,
                }
            }
        };
        // The value once, then each element from it.
        let t = ir::Place::root(ir::PlaceRoot::Local(cx.temp(vt.clone())));
        cx.emit(ir::Stmt::Store(t.clone(), v), span);
        for (i, e) in elems.iter().enumerate() {
            let q = element(cx, &p, *e);
            let l = cx.push(ExprKind::Load(t.clone()), vt.clone(), span);
            let lane = cx.push(ExprKind::Swizzle(l, vec![i as u8]), Type::Scalar(k), span);
            cx.emit(ir::Stmt::Store(q, lane), span);
        }
        Val::Place(t, vt)
    }

    pub(crate) fn assign(
        &mut self,
        cx: &mut FnCx,
        op: Option<ir::BinaryOp>,
        lhs: &ast::Expr,
        rhs: &ast::Expr,
        span: Span,
    ) -> Val {
        if let ast::ExprKind::Member(base, name) = &lhs.kind {
            if let Some(elems) = matrix_elements(&name.name).filter(|e| e.len() > 1) {
                return self.assign_matrix_elements(cx, op, base, name, elems, lhs, rhs, span);
            }
        }
        let target = self.expr(cx, lhs);
        // `x /= 0` and `x %= 0` on an integer target: the same check as for `/` and `%`.
        if matches!(op, Some(ir::BinaryOp::Div | ir::BinaryOp::Rem)) {
            if let Val::Place(_, t) | Val::Value(_, t) = &target {
                let t = t.clone();
                self.check_constant_divisor(&t, rhs);
            }
        }
        if let Val::View(..) = target {
            let _ = self.expr(cx, rhs);
            self.error(
                Diagnostic::error("E0206", lhs.span, "constant buffers are read-only")
                    .with_label("read-only"),
            );
            return Val::Poison;
        }
        match target {
            Val::View(..) => Val::Poison,
            Val::Place(p, ty @ Type::Resource(_)) => {
                // A resource local or field takes the binding the right side names.
                if op.is_some() || (matches!(p.root, ir::PlaceRoot::Global(_)) && p.path.is_empty())
                {
                    let _ = self.expr(cx, rhs);
                    self.error(
                        Diagnostic::error("E0226", lhs.span, "cannot assign to a resource binding")
                            .with_label(
                                "a binding; assign to a local or struct field of resource type",
                            ),
                    );
                    return Val::Poison;
                }
                self.store_resource(cx, p, &ty, rhs)
            }
            Val::Place(p, ty) => {
                if !self.writable(&p, lhs.span) {
                    let _ = self.expr(cx, rhs);
                    return Val::Poison;
                }
                if !ty.is_value() {
                    if op.is_some() {
                        self.error(
                            Diagnostic::error(
                                "E0221",
                                span,
                                format!(
                                    "compound assignment is not defined for `{}`",
                                    self.type_str(&ty)
                                ),
                            )
                            .with_label("not a scalar or vector"),
                        );
                        return Val::Poison;
                    }
                    let v = self.expr(cx, rhs);
                    return match self.view_as_struct(cx, v, rhs.span) {
                        Val::Place(src, sty) if sty == ty => {
                            let pc = cx.clone_place(&p);
                            cx.emit(ir::Stmt::Copy(p, src), span);
                            Val::Place(pc, ty)
                        }
                        Val::Poison | Val::View(..) => Val::Poison,
                        Val::Bits(..) => {
                            self.error(
                                Diagnostic::error(
                                    "E0220",
                                    rhs.span,
                                    "a bitfield is not an aggregate",
                                )
                                .with_label("a bitfield"),
                            );
                            Val::Poison
                        }
                        Val::Place(_, sty) | Val::Value(_, sty) | Val::Texel(_, _, sty) => {
                            self.error(
                                Diagnostic::error(
                                    "E0220",
                                    rhs.span,
                                    format!(
                                        "mismatched types: expected `{}`, found `{}`",
                                        self.type_str(&ty),
                                        self.type_str(&sty)
                                    ),
                                )
                                .with_label(format!("expected `{}`", self.type_str(&ty))),
                            );
                            Val::Poison
                        }
                        Val::Void => {
                            self.error(
                                Diagnostic::error(
                                    "E0220",
                                    rhs.span,
                                    "this call returns nothing (`void`)",
                                )
                                .with_label("no value"),
                            );
                            Val::Poison
                        }
                    };
                }
                let Some(v) = self.value(cx, rhs) else {
                    return Val::Poison;
                };
                let v = match op {
                    Some(op) => {
                        let old = {
                            let pc = cx.clone_place(&p);
                            cx.push(ExprKind::Load(pc), ty.clone(), span)
                        };
                        match self.binary(cx, op, (old, ty.clone()), v, span) {
                            Some(v) => v,
                            None => return Val::Poison,
                        }
                    }
                    None => v,
                };
                let Some(v) = self.coerce(cx, v, &ty, rhs.span) else {
                    return Val::Poison;
                };
                let pc = cx.clone_place(&p);
                cx.emit(ir::Stmt::Store(p, v), span);
                Val::Place(pc, ty)
            }
            Val::Bits(p, b) => {
                if !self.writable(&p, lhs.span) {
                    let _ = self.expr(cx, rhs);
                    return Val::Poison;
                }
                let Some(v) = self.value(cx, rhs) else {
                    return Val::Poison;
                };
                let v = match op {
                    Some(op) => {
                        let pc = cx.clone_place(&p);
                        let old = self.read_bits(cx, pc, b, span);
                        match self.binary(cx, op, old, v, span) {
                            Some(v) => v,
                            None => return Val::Poison,
                        }
                    }
                    None => v,
                };
                let Some(v) = self.coerce(cx, v, &Type::UINT, rhs.span) else {
                    return Val::Poison;
                };
                let pc = cx.clone_place(&p);
                self.write_bits(cx, pc, b, v, span);
                Val::Bits(p, b)
            }
            Val::Texel(g, coord, ty) => {
                if let ir::GlobalKind::Resource {
                    ty:
                        rt @ (ir::ResourceType::Texture2D(..)
                        | ir::ResourceType::Texture(_, _, _, false)),
                    ..
                } = &self.module.global(g).kind
                {
                    let name = self.module.global(g).name.clone();
                    let t = self.type_str(&Type::Resource(rt.clone()));
                    self.error(
                        Diagnostic::error(
                            "E0206",
                            lhs.span,
                            format!("cannot write to `{name}`: a `{t}` is read-only"),
                        )
                        .with_label("read-only; use RWTexture2D"),
                    );
                    return Val::Poison;
                }
                let Some(v) = self.value(cx, rhs) else {
                    return Val::Poison;
                };
                let v = match op {
                    Some(op) => {
                        let c2 = cx.clone_expr(coord);
                        let old = cx.push(ExprKind::TextureLoad(g, c2), ty.clone(), span);
                        match self.binary(cx, op, (old, ty.clone()), v, span) {
                            Some(v) => v,
                            None => return Val::Poison,
                        }
                    }
                    None => v,
                };
                let Some(v) = self.coerce(cx, v, &ty, rhs.span) else {
                    return Val::Poison;
                };
                let c2 = cx.clone_expr(coord);
                cx.emit(ir::Stmt::TextureStore(g, coord, v), span);
                Val::Texel(g, c2, ty)
            }
            Val::Poison => {
                let _ = self.expr(cx, rhs);
                Val::Poison
            }
            Val::Value(..) | Val::Void => {
                self.error(
                    Diagnostic::error("E0226", lhs.span, "cannot assign to this expression")
                        .with_label("not a variable"),
                );
                Val::Poison
            }
        }
    }

    /// The index of field `name` of struct `sid`, or E0223 with a suggestion.
    pub(super) fn field_index(&mut self, sid: ir::StructId, name: &ast::Ident) -> Option<usize> {
        let def = self.module.struct_def(sid);
        if let Some(i) = def.fields.iter().position(|(n, _)| *n == name.name) {
            return Some(i);
        }
        let hint = suggest(&name.name, def.fields.iter().map(|(n, _)| n.as_str()));
        let msg = format!("`{}` has no field `{}`", def.name, name.name);
        self.error(
            Diagnostic::error("E0223", name.span, msg)
                .with_label("unknown field")
                .with_suggestion(hint),
        );
        None
    }

    pub(super) fn member(
        &mut self,
        cx: &mut FnCx,
        base: Val,
        name: &ast::Ident,
        span: Span,
    ) -> Val {
        if let Val::View(cb, sid) = &base {
            if self.field_index(*sid, name).is_none() {
                return Val::Poison;
            }
            let field = ast::Ident {
                name: format!("{cb}.{}", name.name),
                span: name.span,
            };
            return self.ident(cx, &field);
        }
        let ty = match &base {
            Val::View(..) => return Val::Poison,
            Val::Place(_, t) | Val::Value(_, t) | Val::Texel(_, _, t) => t.clone(),
            Val::Bits(_, b) => {
                if b.signed {
                    Type::INT
                } else {
                    Type::UINT
                }
            }
            Val::Poison => return Val::Poison,
            Val::Void => {
                self.error(
                    Diagnostic::error("E0220", span, "this call returns nothing (`void`)")
                        .with_label("no value"),
                );
                return Val::Poison;
            }
        };
        if let Type::Struct(sid) = ty {
            if let Some(b) = self.bitfields.get(&(sid.0, name.name.clone())).copied() {
                return match base {
                    Val::Place(mut p, _) => {
                        p.path.push(ir::PlaceElem::Field(b.storage));
                        Val::Bits(p, b)
                    }
                    _ => Val::Poison,
                };
            }
            let Some(idx) = self.field_index(sid, name) else {
                return Val::Poison;
            };
            let fty = self.module.struct_def(sid).fields[idx].1.clone();
            return match base {
                Val::Place(mut p, _) => {
                    p.path.push(ir::PlaceElem::Field(idx as u32));
                    Val::Place(p, fty)
                }
                _ => Val::Poison,
            };
        }
        if let Type::Matrix(k, r, c) = ty {
            let elems = matrix_elements(&name.name)
                .filter(|e| e.iter().all(|(i, j)| *i < r && *j < c))
                .unwrap_or_default();
            if elems.len() > 1 {
                // A read of several elements: a vector built from each (writes through such a
                // swizzle are not supported, so the result is a value).
                let p = match base {
                    Val::Place(p, _) => p,
                    other => {
                        let Some((v, _)) = self.use_value(cx, other, span) else {
                            return Val::Poison;
                        };
                        let t = cx.temp(ty.clone());
                        cx.emit(
                            ir::Stmt::Store(ir::Place::root(ir::PlaceRoot::Local(t)), v),
                            span,
                        );
                        ir::Place::root(ir::PlaceRoot::Local(t))
                    }
                };
                let mut parts = Vec::new();
                for (row, col) in &elems {
                    let mut q = cx.clone_place(&p);
                    let ri = cx.push(
                        ExprKind::Literal(ir::Literal::Uint(*row as u32)),
                        Type::UINT,
                        span,
                    );
                    q.path.push(ir::PlaceElem::Index(ri));
                    if c > 1 {
                        q.path.push(ir::PlaceElem::Components(vec![*col]));
                    }
                    parts.push(cx.push(ExprKind::Load(q), Type::Scalar(k), span));
                }
                let vt = Type::vec(k, elems.len() as u8);
                return Val::Value(cx.push(ExprKind::Compose(parts), vt.clone(), span), vt);
            }
            let Some((row, col)) = elems.first().copied() else {
                self.error(
                    Diagnostic::error(
                        "E0224",
                        name.span,
                        format!(
                            "invalid matrix member `{}` on `{}`",
                            name.name,
                            self.type_str(&ty)
                        ),
                    )
                    .with_label("use `_m01` (from 0) or `_12` (from 1), up to four: `_m00_m11`"),
                );
                return Val::Poison;
            };
            let p = match base {
                Val::Place(p, _) => p,
                other => {
                    let Some((v, _)) = self.use_value(cx, other, span) else {
                        return Val::Poison;
                    };
                    let t = cx.temp(ty.clone());
                    cx.emit(
                        ir::Stmt::Store(ir::Place::root(ir::PlaceRoot::Local(t)), v),
                        span,
                    );
                    ir::Place::root(ir::PlaceRoot::Local(t))
                }
            };
            let mut p = p;
            let ri = cx.push(
                ExprKind::Literal(ir::Literal::Uint(row as u32)),
                Type::UINT,
                span,
            );
            p.path.push(ir::PlaceElem::Index(ri));
            if c > 1 {
                p.path.push(ir::PlaceElem::Components(vec![col]));
            }
            return Val::Place(p, Type::Scalar(k));
        }
        if let (Some(k), Some(n)) = (ty.scalar_kind(), ty.components()) {
            let Some(pat) = swizzle_pattern(&name.name) else {
                self.error(
                    Diagnostic::error(
                        "E0224",
                        name.span,
                        format!(
                            "invalid swizzle `{}` on `{}`",
                            name.name,
                            self.type_str(&ty)
                        ),
                    )
                    .with_label("use 1 to 4 of x, y, z, w (or r, g, b, a)"),
                );
                return Val::Poison;
            };
            if let Some(bad) = pat.iter().find(|c| **c >= n) {
                self.error(
                    Diagnostic::error(
                        "E0224",
                        name.span,
                        format!(
                            "swizzle component `{}` is out of range for `{}`",
                            ['x', 'y', 'z', 'w'][*bad as usize],
                            self.type_str(&ty)
                        ),
                    )
                    .with_label("no such component"),
                );
                return Val::Poison;
            }
            let rty = Type::vec(k, pat.len() as u8);
            let rw_texel = |s: &Self, g: ir::GlobalId| {
                matches!(
                    s.module.global(g).kind,
                    ir::GlobalKind::Resource {
                        ty: ir::ResourceType::RwTexture2D(..)
                            | ir::ResourceType::Texture(_, _, _, true),
                        ..
                    }
                )
            };
            return match base {
                Val::Place(mut p, _) if n > 1 => {
                    // A swizzle of a swizzle (`v.wwxz.ywzw`) is one selection: a place has at
                    // most one `Components` step, last.
                    match p.path.last_mut() {
                        Some(ir::PlaceElem::Components(prev)) => {
                            *prev = pat.iter().map(|i| prev[*i as usize]).collect();
                        }
                        _ => p.path.push(ir::PlaceElem::Components(pat)),
                    }
                    Val::Place(p, rty)
                }
                // `Out[p].rgb += c`: components of a writable texel are a place.
                Val::Texel(g, coord, _) if n > 1 && rw_texel(self, g) => {
                    let mut p = ir::Place::root(ir::PlaceRoot::Global(g));
                    p.path.push(ir::PlaceElem::Texel(coord));
                    p.path.push(ir::PlaceElem::Components(pat));
                    Val::Place(p, rty)
                }
                other => {
                    let Some((v, _)) = self.use_value(cx, other, span) else {
                        return Val::Poison;
                    };
                    Val::Value(cx.push(ExprKind::Swizzle(v, pat), rty.clone(), span), rty)
                }
            };
        }
        self.error(
            Diagnostic::error(
                "E0223",
                name.span,
                format!("`{}` has no member `{}`", self.type_str(&ty), name.name),
            )
            .with_label("unknown member"),
        );
        Val::Poison
    }

    pub(super) fn index(&mut self, cx: &mut FnCx, base: Val, index: &ast::Expr, span: Span) -> Val {
        // A buffer or texture held in a struct field or local: through an alias bound to it.
        let base = match base {
            Val::Place(p, Type::Resource(rt))
                if !(matches!(p.root, ir::PlaceRoot::Global(_)) && p.path.is_empty()) =>
            {
                let g = self.materialize_resource(cx, p, &rt, span);
                Val::Place(
                    ir::Place::root(ir::PlaceRoot::Global(g)),
                    Type::Resource(rt),
                )
            }
            b => b,
        };
        let Some(iv) = self.value(cx, index) else {
            return Val::Poison;
        };
        if let Val::View(name, _) = &base {
            self.error(
                Diagnostic::error(
                    "E0231",
                    span,
                    format!("`{name}` is a ConstantBuffer and cannot be indexed"),
                )
                .with_label("not an array"),
            );
            return Val::Poison;
        }
        // A bitfield is a scalar: indexing it is indexing its value.
        let base = match base {
            Val::Bits(p, b) => match self.use_value(cx, Val::Bits(p, b), span) {
                Some((v, t)) => Val::Value(v, t),
                None => Val::Poison,
            },
            other => other,
        };
        match base {
            Val::View(..) | Val::Bits(..) => Val::Poison,
            Val::Place(
                p,
                Type::Resource(
                    ir::ResourceType::RwTexture2D(k, n) | ir::ResourceType::Texture2D(k, n),
                ),
            ) => {
                let ir::PlaceRoot::Global(g) = p.root else {
                    return Val::Poison;
                };
                let Some(c) = self.coerce(cx, iv, &Type::vec(ScalarKind::Uint, 2), index.span)
                else {
                    return Val::Poison;
                };
                Val::Texel(g, c, Type::vec(k, n))
            }
            Val::Place(p, Type::Resource(ir::ResourceType::Texture(shape, k, n, _)))
                if !shape.cube() =>
            {
                // Texel (x, y, layer): 1D textures take one coordinate.
                let ir::PlaceRoot::Global(g) = p.root else {
                    return Val::Poison;
                };
                let u3 = Type::vec(ScalarKind::Uint, 3);
                let c = if shape == dxr_abi::TextureShape::Tex1D {
                    let Some(x) = self.coerce(cx, iv, &Type::UINT, index.span) else {
                        return Val::Poison;
                    };
                    let z = cx.push(ExprKind::Literal(ir::Literal::Uint(0)), Type::UINT, span);
                    let z2 = cx.push(ExprKind::Literal(ir::Literal::Uint(0)), Type::UINT, span);
                    cx.push(ExprKind::Compose(vec![x, z, z2]), u3, span)
                } else if shape == dxr_abi::TextureShape::Tex1DArray {
                    // (x, slice) → (x, 0, slice)
                    let u2 = Type::vec(ScalarKind::Uint, 2);
                    let Some(xs) = self.coerce(cx, iv, &u2, index.span) else {
                        return Val::Poison;
                    };
                    let xs2 = cx.clone_expr(xs);
                    let x = cx.push(ExprKind::Swizzle(xs, vec![0]), Type::UINT, span);
                    let sl = cx.push(ExprKind::Swizzle(xs2, vec![1]), Type::UINT, span);
                    let z = cx.push(ExprKind::Literal(ir::Literal::Uint(0)), Type::UINT, span);
                    cx.push(ExprKind::Compose(vec![x, z, sl]), u3, span)
                } else {
                    let Some(c) = self.coerce(cx, iv, &u3, index.span) else {
                        return Val::Poison;
                    };
                    c
                };
                Val::Texel(g, c, Type::vec(k, n))
            }
            Val::Place(
                _,
                Type::Resource(
                    ref rt @ ir::ResourceType::Buffer {
                        stream: ir::Stream::Append | ir::Stream::Consume,
                        ..
                    },
                ),
            ) => {
                let t = self.type_str(&Type::Resource(rt.clone()));
                self.error(
                    Diagnostic::error(
                        "E0231",
                        span,
                        format!(
                            "`{t}` is not indexed: its elements go through `Append` and `Consume`"
                        ),
                    )
                    .with_label("indexing a stream buffer"),
                );
                Val::Poison
            }
            Val::Place(mut p, Type::Resource(ir::ResourceType::Buffer { elem, .. })) => {
                // An element of a buffer; bounds-checked against the bound element count.
                let Some(i) = self.coerce(cx, iv, &Type::UINT, index.span) else {
                    return Val::Poison;
                };
                p.path.push(ir::PlaceElem::Index(i));
                Val::Place(p, *elem)
            }
            Val::Place(mut p, Type::Matrix(k, _, c)) => {
                // `m[i]` is row i.
                let Some(i) = self.coerce(cx, iv, &Type::UINT, index.span) else {
                    return Val::Poison;
                };
                p.path.push(ir::PlaceElem::Index(i));
                Val::Place(p, Type::vec(k, c))
            }
            Val::Value(m, ty @ Type::Matrix(k, _, c)) => {
                let t = cx.temp(ty);
                cx.emit(
                    ir::Stmt::Store(ir::Place::root(ir::PlaceRoot::Local(t)), m),
                    span,
                );
                let Some(i) = self.coerce(cx, iv, &Type::UINT, index.span) else {
                    return Val::Poison;
                };
                let mut p = ir::Place::root(ir::PlaceRoot::Local(t));
                p.path.push(ir::PlaceElem::Index(i));
                Val::Place(p, Type::vec(k, c))
            }
            Val::Place(mut p, Type::Array(elem, _)) => {
                let Some(i) = self.coerce(cx, iv, &Type::UINT, index.span) else {
                    return Val::Poison;
                };
                p.path.push(ir::PlaceElem::Index(i));
                Val::Place(p, *elem)
            }
            Val::Value(v, ty @ Type::Vector(..)) => {
                // `f()[i]`: index a temporary.
                let t = cx.temp(ty.clone());
                cx.emit(
                    ir::Stmt::Store(ir::Place::root(ir::PlaceRoot::Local(t)), v),
                    span,
                );
                let p = ir::Place::root(ir::PlaceRoot::Local(t));
                self.index_vector(cx, p, ty, iv, index)
            }
            Val::Place(p, ty @ Type::Vector(..)) => self.index_vector(cx, p, ty, iv, index),
            Val::Poison => Val::Poison,
            Val::Place(_, t) | Val::Value(_, t) | Val::Texel(_, _, t) => {
                self.error(
                    Diagnostic::error(
                        "E0231",
                        span,
                        format!("`{}` cannot be indexed", self.type_str(&t)),
                    )
                    .with_label("not an array, vector or texture"),
                );
                Val::Poison
            }
            Val::Void => Val::Poison,
        }
    }

    /// `v[i]`: a component; with a run-time index, a `Lane` place step.
    pub(super) fn index_vector(
        &mut self,
        cx: &mut FnCx,
        mut p: ir::Place,
        ty: Type,
        iv: (ExprId, Type),
        index: &ast::Expr,
    ) -> Val {
        let Type::Vector(k, n) = ty else {
            return Val::Poison;
        };
        let ExprKind::Literal(lit) = cx.func.exprs[iv.0 .0 as usize].kind else {
            let Some(i) = self.coerce(cx, iv, &Type::UINT, index.span) else {
                return Val::Poison;
            };
            p.path.push(ir::PlaceElem::Lane(i));
            return Val::Place(p, Type::Scalar(k));
        };
        let i = match lit {
            ir::Literal::Int(i) if (0..n as i32).contains(&i) => i as u8,
            ir::Literal::Uint(i) if i < n as u32 => i as u8,
            _ => {
                self.error(
                    Diagnostic::error("E0231", index.span, "vector index out of range").with_label(
                        format!(
                            "`{}` has {n} components",
                            self.type_str(&Type::Vector(k, n))
                        ),
                    ),
                );
                return Val::Poison;
            }
        };
        p.path.push(ir::PlaceElem::Components(vec![i]));
        Val::Place(p, Type::Scalar(k))
    }

    /// A bitfield's value: its bits of the storage word, sign-extended for `int` fields.
    pub(crate) fn read_bits(
        &mut self,
        cx: &mut FnCx,
        p: ir::Place,
        b: crate::BitField,
        span: Span,
    ) -> (ExprId, Type) {
        let word = if b.signed {
            let w = cx.push(ExprKind::Load(p), Type::INT, span);
            cx.push(ExprKind::Convert(w), Type::UINT, span)
        } else {
            cx.push(ExprKind::Load(p), Type::UINT, span)
        };
        let lit = |cx: &mut FnCx, v: u32| {
            cx.push(ExprKind::Literal(ir::Literal::Uint(v)), Type::UINT, span)
        };
        // Up to the field's top bit, then down to its bottom (arithmetic for `int`).
        let up = lit(cx, 32 - b.shift - b.width);
        let high = cx.push(
            ExprKind::Binary(ir::BinaryOp::Shl, word, up),
            Type::UINT,
            span,
        );
        let ty = if b.signed { Type::INT } else { Type::UINT };
        let high = if b.signed {
            cx.push(ExprKind::Convert(high), Type::INT, span)
        } else {
            high
        };
        let down = lit(cx, 32 - b.width);
        let v = cx.push(
            ExprKind::Binary(ir::BinaryOp::Shr, high, down),
            ty.clone(),
            span,
        );
        (v, ty)
    }

    /// Stores `v`'s low bits into a bitfield, keeping the storage word's other bits.
    pub(crate) fn write_bits(
        &mut self,
        cx: &mut FnCx,
        p: ir::Place,
        b: crate::BitField,
        v: ExprId,
        span: Span,
    ) {
        let lit = |cx: &mut FnCx, v: u32| {
            cx.push(ExprKind::Literal(ir::Literal::Uint(v)), Type::UINT, span)
        };
        let mask = if b.width == 32 {
            u32::MAX
        } else {
            ((1u32 << b.width) - 1) << b.shift
        };
        let pc = cx.clone_place(&p);
        let word = if b.signed {
            let w = cx.push(ExprKind::Load(pc), Type::INT, span);
            cx.push(ExprKind::Convert(w), Type::UINT, span)
        } else {
            cx.push(ExprKind::Load(pc), Type::UINT, span)
        };
        let keep = lit(cx, !mask);
        let kept = cx.push(
            ExprKind::Binary(ir::BinaryOp::And, word, keep),
            Type::UINT,
            span,
        );
        let shift = lit(cx, b.shift);
        let moved = cx.push(
            ExprKind::Binary(ir::BinaryOp::Shl, v, shift),
            Type::UINT,
            span,
        );
        let m = lit(cx, mask);
        let moved = cx.push(
            ExprKind::Binary(ir::BinaryOp::And, moved, m),
            Type::UINT,
            span,
        );
        let new = cx.push(
            ExprKind::Binary(ir::BinaryOp::Or, kept, moved),
            Type::UINT,
            span,
        );
        // The storage word of an `int` bitfield group is an `int`: same bits.
        let new = if b.signed {
            cx.push(ExprKind::Convert(new), Type::INT, span)
        } else {
            new
        };
        cx.emit(ir::Stmt::Store(p, new), span);
    }

    /// A `ConstantBuffer<T>` used as a whole (assigned, passed as a `T`): a local copy of its
    /// members, each converted from constant-buffer packing. Other values pass through.
    pub(crate) fn view_as_struct(&mut self, cx: &mut FnCx, v: Val, span: Span) -> Val {
        let Val::View(cb, sid) = v else { return v };
        let ty = Type::Struct(sid);
        let tmp = cx.temp(ty.clone());
        let fields = self.module.struct_def(sid).fields.clone();
        for (i, (fname, fty)) in fields.iter().enumerate() {
            let field = ast::Ident {
                name: format!("{cb}.{fname}"),
                span,
            };
            let mut dst = ir::Place::root(ir::PlaceRoot::Local(tmp));
            dst.path.push(ir::PlaceElem::Field(i as u32));
            match self.ident(cx, &field) {
                Val::Place(src, _) if fty.is_value() => {
                    let e = cx.push(ExprKind::Load(src), fty.clone(), span);
                    cx.emit(ir::Stmt::Store(dst, e), span);
                }
                Val::Place(src, _) => cx.emit(ir::Stmt::Copy(dst, src), span),
                _ => return Val::Poison,
            }
        }
        Val::Place(ir::Place::root(ir::PlaceRoot::Local(tmp)), ty)
    }
}
