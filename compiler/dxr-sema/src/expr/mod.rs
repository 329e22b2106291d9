//! Expressions: typing with HLSL's implicit conversions, and lowering to IR expression trees.

mod convert;
mod operators;
mod places;
mod resources;

use crate::{GlobalName, Sema};
use dxr_diag::{suggest, Diagnostic, Span};
use dxr_ir::{self as ir, ExprId, ExprKind, ScalarKind, Type};
use dxr_syntax::ast;
use operators::binop;
pub(crate) use operators::common_kind;
use std::collections::HashMap;

/// What an expression denotes before it is used.
#[derive(Clone, Debug)]
pub(crate) enum Val {
    /// A scalar or vector value.
    Value(ExprId, Type),
    /// An lvalue of any type.
    Place(ir::Place, Type),
    /// `tex[coord]`: a texel of a RWTexture2D.
    Texel(ir::GlobalId, ExprId, Type),
    /// A bitfield: its bits in the `uint`/`int` storage field at the place.
    Bits(ir::Place, crate::BitField),
    /// The result of a `void` call.
    Void,
    /// A `ConstantBuffer<S>` named by the string: only `.member` may follow.
    View(String, ir::StructId),
    /// An expression that already failed; uses of it report nothing more.
    Poison,
}

/// The function being lowered.
/// What a block-scope name stands for.
#[derive(Clone, Copy, Debug)]
pub(crate) enum ScopeVar {
    /// A local variable.
    Local(ir::LocalId),
    /// A `static` local: a per-invocation global with block scope.
    Static(ir::GlobalId),
}

pub(crate) struct FnCx {
    pub id: ir::FuncId,
    pub func: ir::Function,
    pub scopes: Vec<HashMap<String, ScopeVar>>,
    pub params: HashMap<String, u32>,
    /// Blocks being filled; statements go to the last one.
    pub blocks: Vec<ir::Block>,
    /// > 0 while a `static const` initializer is expanded: locals are not visible there.
    pub global_only: u32,
    /// In a method: the struct whose fields are in scope through `this` (parameter 0).
    pub this_struct: Option<ir::StructId>,
    /// Enclosing breakable statements, innermost last: `true` for a switch, `false` for a loop.
    pub breakables: Vec<bool>,
    /// Resource parameters of this function instance: name, the resource it stands for.
    pub resource_aliases: Vec<(String, ir::GlobalId, Type)>,
    /// Per enclosing switch, innermost last: the flag a `continue` inside it sets before
    /// breaking out (created on first use), tested after the switch.
    pub switch_continue: Vec<Option<ir::LocalId>>,
    /// Float literals (and their negations) at the precision they were written in: converting
    /// one to `double` uses this value, as DXC folds literals at higher precision.
    pub wide_literals: HashMap<ExprId, f64>,
}

impl FnCx {
    pub fn new(id: ir::FuncId, func: ir::Function) -> FnCx {
        let params = func
            .params
            .iter()
            .enumerate()
            .map(|(i, p)| (p.name.clone(), i as u32))
            .collect();
        FnCx {
            id,
            func,
            scopes: vec![HashMap::new()],
            params,
            blocks: vec![Vec::new()],
            global_only: 0,
            this_struct: None,
            switch_continue: Vec::new(),
            resource_aliases: Vec::new(),
            breakables: Vec::new(),
            wide_literals: HashMap::new(),
        }
    }

    pub fn emit(&mut self, s: ir::Stmt, span: Span) {
        self.blocks
            .last_mut()
            .expect("a block is open")
            .push((s, span));
    }

    pub fn push(&mut self, kind: ExprKind, ty: Type, span: Span) -> ExprId {
        let id = ExprId(self.func.exprs.len() as u32);
        self.func.exprs.push(ir::Expr { kind, ty, span });
        id
    }

    pub fn new_local(&mut self, name: &str, ty: Type) -> ir::LocalId {
        let id = ir::LocalId(self.func.locals.len() as u32);
        self.func.locals.push(ir::Local {
            name: name.to_string(),
            ty,
        });
        id
    }

    pub fn temp(&mut self, ty: Type) -> ir::LocalId {
        let n = self.func.locals.len();
        self.new_local(&format!("$t{n}"), ty)
    }

    fn lookup_local(&self, name: &str) -> Option<ScopeVar> {
        if self.global_only > 0 {
            return None;
        }
        self.scopes.iter().rev().find_map(|s| s.get(name).copied())
    }

    fn visible_names(&self) -> Vec<String> {
        let mut v: Vec<String> = self.scopes.iter().flat_map(|s| s.keys().cloned()).collect();
        v.extend(self.params.keys().cloned());
        v
    }

    /// A deep copy of an expression tree (each id has one parent, so reuse needs a copy).
    pub fn clone_expr(&mut self, id: ExprId) -> ExprId {
        let e = self.func.exprs[id.0 as usize].clone();
        let kind = match e.kind {
            ExprKind::Literal(_) | ExprKind::SystemValue(_) => e.kind,
            ExprKind::Load(p) => ExprKind::Load(self.clone_place(&p)),
            ExprKind::Compose(v) => {
                ExprKind::Compose(v.iter().map(|i| self.clone_expr(*i)).collect())
            }
            ExprKind::Splat(a) => ExprKind::Splat(self.clone_expr(a)),
            ExprKind::Swizzle(a, c) => ExprKind::Swizzle(self.clone_expr(a), c),
            ExprKind::Unary(op, a) => ExprKind::Unary(op, self.clone_expr(a)),
            ExprKind::Binary(op, a, b) => {
                let a = self.clone_expr(a);
                ExprKind::Binary(op, a, self.clone_expr(b))
            }
            ExprKind::Convert(a) => ExprKind::Convert(self.clone_expr(a)),
            ExprKind::Select(c, a, b) => {
                let c = self.clone_expr(c);
                let a = self.clone_expr(a);
                ExprKind::Select(c, a, self.clone_expr(b))
            }
            ExprKind::Math(f, v) => {
                ExprKind::Math(f, v.iter().map(|i| self.clone_expr(*i)).collect())
            }
            ExprKind::TextureLoad(g, c) => ExprKind::TextureLoad(g, self.clone_expr(c)),
            ExprKind::MatrixResize(m) => ExprKind::MatrixResize(self.clone_expr(m)),
            ExprKind::ResourceInfo(..) | ExprKind::ResourceSlot(_) => e.kind,
            ExprKind::RawLoad(g, a) => ExprKind::RawLoad(g, self.clone_expr(a)),
            ExprKind::Gather {
                texture,
                sampler,
                uv,
                channel,
                compare,
            } => {
                let uv = self.clone_expr(uv);
                ExprKind::Gather {
                    texture,
                    sampler,
                    uv,
                    channel,
                    compare: compare.map(|c| self.clone_expr(c)),
                }
            }
            ExprKind::SampleCmp {
                texture,
                sampler,
                uv,
                compare,
            } => {
                let uv = self.clone_expr(uv);
                ExprKind::SampleCmp {
                    texture,
                    sampler,
                    uv,
                    compare: self.clone_expr(compare),
                }
            }
            ExprKind::Sample {
                texture,
                sampler,
                uv,
                lod,
            } => {
                let uv = self.clone_expr(uv);
                ExprKind::Sample {
                    texture,
                    sampler,
                    uv,
                    lod: self.clone_expr(lod),
                }
            }
        };
        self.push(kind, e.ty, e.span)
    }

    pub fn clone_place(&mut self, p: &ir::Place) -> ir::Place {
        ir::Place {
            root: p.root,
            path: p
                .path
                .iter()
                .map(|e| match e {
                    ir::PlaceElem::Index(i) => ir::PlaceElem::Index(self.clone_expr(*i)),
                    ir::PlaceElem::Lane(i) => ir::PlaceElem::Lane(self.clone_expr(*i)),
                    ir::PlaceElem::Byte(i) => ir::PlaceElem::Byte(self.clone_expr(*i)),
                    ir::PlaceElem::Texel(i) => ir::PlaceElem::Texel(self.clone_expr(*i)),
                    other => other.clone(),
                })
                .collect(),
        }
    }
}

impl Sema<'_> {
    pub(crate) fn type_str(&self, t: &Type) -> String {
        self.module.type_name(t)
    }

    /// Lowers an expression to what it denotes.
    pub(crate) fn expr(&mut self, cx: &mut FnCx, e: &ast::Expr) -> Val {
        use ast::ExprKind as K;
        match &e.kind {
            K::Int(i) => {
                // C's rule: the first of int, uint, int64_t, uint64_t that holds the value
                // (`u` skips the signed ones, `l` the 32-bit ones).
                let v = i.value;
                let (lit, ty) = if !i.long && !i.unsigned && v <= i32::MAX as u64 {
                    (ir::Literal::Int(v as i32), Type::INT)
                } else if !i.long && v <= u32::MAX as u64 {
                    (ir::Literal::Uint(v as u32), Type::UINT)
                } else if !i.unsigned && v <= i64::MAX as u64 {
                    (
                        ir::Literal::Int64(v as i64),
                        Type::Scalar(ScalarKind::Int64),
                    )
                } else {
                    (ir::Literal::Uint64(v), Type::Scalar(ScalarKind::Uint64))
                };
                Val::Value(cx.push(ExprKind::Literal(lit), ty.clone(), e.span), ty)
            }
            K::Float(f) => {
                if f.suffix == Some('l') {
                    let ty = Type::Scalar(ScalarKind::Double);
                    let id = cx.push(
                        ExprKind::Literal(ir::Literal::Double(f.value)),
                        ty.clone(),
                        e.span,
                    );
                    return Val::Value(id, ty);
                }
                let id = cx.push(
                    ExprKind::Literal(ir::Literal::Float(f.value as f32)),
                    Type::FLOAT,
                    e.span,
                );
                cx.wide_literals.insert(id, f.value);
                Val::Value(id, Type::FLOAT)
            }
            K::Bool(b) => Val::Value(
                cx.push(ExprKind::Literal(ir::Literal::Bool(*b)), Type::BOOL, e.span),
                Type::BOOL,
            ),
            K::Str(_) => {
                self.error(
                    Diagnostic::error("E0227", e.span, "strings are only allowed in attributes")
                        .with_label("string here"),
                );
                Val::Poison
            }
            K::Ident(id) => self.ident(cx, id),
            K::Unary(op, a) => self.unary(cx, *op, a, e.span),
            K::Binary(op @ (ast::BinOp::LogAnd | ast::BinOp::LogOr), a, b) => {
                self.short_circuit(cx, *op == ast::BinOp::LogAnd, a, b, e.span)
            }
            K::Binary(op, a, b) => {
                let divisor: Option<&ast::Expr> =
                    matches!(op, ast::BinOp::Div | ast::BinOp::Rem).then_some(&**b);
                let va = self.expr(cx, a);
                if let Some(v) =
                    self.struct_operator(cx, &va, op.symbol(), std::slice::from_ref(b), e.span)
                {
                    return v;
                }
                let (Some(a), Some(b)) = (self.use_value(cx, va, a.span), self.value(cx, b)) else {
                    return Val::Poison;
                };
                match self.binary(cx, binop(*op), a, b, e.span) {
                    Some((id, ty)) => {
                        if let Some(d) = divisor {
                            self.check_constant_divisor(&ty, d);
                        }
                        Val::Value(id, ty)
                    }
                    None => Val::Poison,
                }
            }
            K::Assign(op, a, b) => self.assign(cx, op.map(binop), a, b, e.span),
            K::Ternary(c, a_expr, b_expr) => {
                let c = self.value(cx, c);
                // Each operand in its own block: only the chosen one runs.
                let arm = |s: &mut Self, cx: &mut FnCx, x: &ast::Expr| {
                    cx.blocks.push(Vec::new());
                    let v = s.expr(cx, x);
                    (v, cx.blocks.pop().unwrap_or_default())
                };
                let (va, mut block_a) = arm(self, cx, a_expr);
                let (vb, mut block_b) = arm(self, cx, b_expr);
                if let (
                    Val::Place(pa, ta @ (Type::Struct(_) | Type::Array(..))),
                    Val::Place(pb, tb),
                ) = (&va, &vb)
                {
                    // `c ? s1 : s2` on structs or arrays: the chosen operand is copied.
                    let Some(c) = c.and_then(|c| self.coerce(cx, c, &Type::BOOL, e.span)) else {
                        return Val::Poison;
                    };
                    if ta != tb {
                        self.error(
                            Diagnostic::error(
                                "E0220",
                                e.span,
                                format!(
                                    "the operands of `?:` differ: `{}` and `{}`",
                                    self.type_str(ta),
                                    self.type_str(tb)
                                ),
                            )
                            .with_label("mismatched operands"),
                        );
                        return Val::Poison;
                    }
                    let t = ir::Place::root(ir::PlaceRoot::Local(cx.temp(ta.clone())));
                    block_a.push((ir::Stmt::Copy(t.clone(), pa.clone()), e.span));
                    block_b.push((ir::Stmt::Copy(t.clone(), pb.clone()), e.span));
                    cx.emit(ir::Stmt::If(c, block_a, block_b), e.span);
                    return Val::Place(t, ta.clone());
                }
                let as_value =
                    |s: &mut Self, cx: &mut FnCx, v: Val, block: ir::Block, x: &ast::Expr| {
                        cx.blocks.push(block);
                        let v = s.use_value(cx, v, x.span);
                        (v, cx.blocks.pop().unwrap_or_default())
                    };
                let (a, block_a) = as_value(self, cx, va, block_a, a_expr);
                let (b, block_b) = as_value(self, cx, vb, block_b, b_expr);
                let (Some(c), Some(a), Some(b)) = (c, a, b) else {
                    return Val::Poison;
                };
                if c.1.components() != Some(1) {
                    self.error(
                        Diagnostic::error(
                            "E0222",
                            e.span,
                            "the condition of `?:` must be a scalar (HLSL 2021); use `select()` for vectors",
                        )
                        .with_label("vector condition"),
                    );
                    return Val::Poison;
                }
                let Some(c) = self.coerce(cx, c, &Type::BOOL, e.span) else {
                    return Val::Poison;
                };
                let Some(ty) = self.unify(&a.1, &b.1, e.span) else {
                    return Val::Poison;
                };
                if block_a.is_empty() && block_b.is_empty() {
                    // Pure operands: one select, both sides evaluated (no observable difference).
                    let (Some(a), Some(b)) = (
                        self.coerce(cx, a, &ty, e.span),
                        self.coerce(cx, b, &ty, e.span),
                    ) else {
                        return Val::Poison;
                    };
                    return Val::Value(cx.push(ExprKind::Select(c, a, b), ty.clone(), e.span), ty);
                }
                // HLSL 2021: only the chosen operand is evaluated.
                let t = ir::Place::root(ir::PlaceRoot::Local(cx.temp(ty.clone())));
                let arm = |s: &mut Self, cx: &mut FnCx, block: ir::Block, v| {
                    cx.blocks.push(block);
                    if let Some(v) = s.coerce(cx, v, &ty, e.span) {
                        cx.emit(ir::Stmt::Store(t.clone(), v), e.span);
                    }
                    cx.blocks.pop().unwrap_or_default()
                };
                let then = arm(self, cx, block_a, a);
                let els = arm(self, cx, block_b, b);
                cx.emit(ir::Stmt::If(c, then, els), e.span);
                Val::Place(t, ty)
            }
            K::Call(callee, args) => self.call(cx, callee, args, e.span),
            K::Construct(t, args) => self.construct(cx, t, args, e.span),
            K::Cast(t, a) => self.cast(cx, t, a, e.span),
            K::TemplateName(m, _) | K::TemplateMember(_, m, _) => {
                self.error(
                    Diagnostic::error(
                        "E0230",
                        m.span,
                        format!("`{}<…>` is a method: call it", m.name),
                    )
                    .with_label("not called"),
                );
                Val::Poison
            }
            K::Member(base, name) => {
                let base = self.expr(cx, base);
                self.member(cx, base, name, e.span)
            }
            K::Index(base, index) => {
                if let ast::ExprKind::Ident(id) = &base.kind {
                    if let Some(GlobalName::ResourceArray(ids, ty, unbounded)) =
                        self.lookup_global(&id.name)
                    {
                        return self.resource_element(cx, id, &ids, ty, unbounded, index);
                    }
                }
                let base = self.expr(cx, base);
                if let Some(v) =
                    self.struct_operator(cx, &base, "[]", std::slice::from_ref(index), e.span)
                {
                    return v;
                }
                self.index(cx, base, index, e.span)
            }
            K::InitList(_) => {
                self.error(
                    Diagnostic::error(
                        "E0228",
                        e.span,
                        "an initializer list is only allowed in a declaration",
                    )
                    .with_label("initializer list here"),
                );
                Val::Poison
            }
            K::Comma(a, b) => {
                let _ = self.expr(cx, a);
                self.expr(cx, b)
            }
            K::SizeOf(t) => {
                // A type, or a variable's type (`sizeof(x)`): bytes in memory (DXC's layout).
                let before = self.diags.len();
                let ty = match self.resolve_type(t) {
                    Some(ty) => Some(ty),
                    None if t.args.is_empty() => {
                        self.diags.truncate(before);
                        let id = ast::Expr {
                            kind: ast::ExprKind::Ident(t.name.clone()),
                            span: t.span,
                        };
                        match self.expr(cx, &id) {
                            Val::Value(_, ty) | Val::Place(_, ty) | Val::Texel(_, _, ty) => {
                                Some(ty)
                            }
                            _ => None,
                        }
                    }
                    None => None,
                };
                let Some(ty) = ty else {
                    return Val::Poison;
                };
                let n = self.module.size_of(&ty);
                Val::Value(
                    cx.push(ExprKind::Literal(ir::Literal::Uint(n)), Type::UINT, e.span),
                    Type::UINT,
                )
            }
            K::Error => Val::Poison,
        }
    }

    fn ident(&mut self, cx: &mut FnCx, id: &ast::Ident) -> Val {
        if let Some(ScopeVar::Static(g)) = cx.lookup_local(&id.name) {
            let (ir::GlobalKind::Static { ty, .. } | ir::GlobalKind::Constant { ty, .. }) =
                &self.module.global(g).kind
            else {
                return Val::Poison;
            };
            return Val::Place(ir::Place::root(ir::PlaceRoot::Global(g)), ty.clone());
        }
        if let Some(ScopeVar::Local(l)) = cx.lookup_local(&id.name) {
            let ty = cx.func.locals[l.0 as usize].ty.clone();
            if ty == Type::Void {
                // Declared with an unknown type, already reported.
                return Val::Poison;
            }
            return Val::Place(ir::Place::root(ir::PlaceRoot::Local(l)), ty);
        }
        if cx.global_only == 0 {
            if let Some((_, g, ty)) = cx.resource_aliases.iter().find(|(n, _, _)| *n == id.name) {
                return Val::Place(ir::Place::root(ir::PlaceRoot::Global(*g)), ty.clone());
            }
            if let Some(p) = cx.params.get(&id.name) {
                let ty = cx.func.params[*p as usize].ty.clone();
                if ty == Type::Void {
                    // A parameter whose declaration was rejected, already reported.
                    return Val::Poison;
                }
                return Val::Place(ir::Place::root(ir::PlaceRoot::Param(*p)), ty);
            }
        }
        if let Some(this) = cx.this_struct {
            if cx.global_only == 0 {
                if let Some(b) = self.bitfields.get(&(this.0, id.name.clone())).copied() {
                    let mut p = ir::Place::root(ir::PlaceRoot::Param(0));
                    p.path.push(ir::PlaceElem::Field(b.storage));
                    return Val::Bits(p, b);
                }
                let def = self.module.struct_def(this);
                if let Some(i) = def.fields.iter().position(|(n, _)| *n == id.name) {
                    let ty = def.fields[i].1.clone();
                    let mut p = ir::Place::root(ir::PlaceRoot::Param(0));
                    p.path.push(ir::PlaceElem::Field(i as u32));
                    return Val::Place(p, ty);
                }
            }
        }
        match self.lookup_global(&id.name) {
            Some(GlobalName::Global(g, ty)) => {
                if g.0 == u32::MAX {
                    return Val::Poison;
                }
                let place = ir::Place::root(ir::PlaceRoot::Global(g));
                if let ir::GlobalKind::GroupShared { .. } = self.module.global(g).kind {
                    // Thread-group memory is a row of the stage table: compute only.
                    self.facts_of(cx.id)
                        .intrinsics
                        .push((dxr_abi::Intrinsic::Groupshared, id.span));
                }
                let in_cbuffer = matches!(
                    self.module.global(g).kind,
                    ir::GlobalKind::CBufferField { .. }
                );
                if in_cbuffer && ty.matrix_dims().is_some() {
                    // Constant-buffer matrices have their own packing: read them whole.
                    return Val::Value(cx.push(ExprKind::Load(place), ty.clone(), id.span), ty);
                }
                if in_cbuffer && matches!(ty, Type::Struct(_) | Type::Array(..)) {
                    // Aggregates too: copied out of the constant-buffer layout into private
                    // memory, where indexing, members and calls work as for any variable.
                    let t = ir::Place::root(ir::PlaceRoot::Local(cx.temp(ty.clone())));
                    cx.emit(ir::Stmt::Copy(t.clone(), place), id.span);
                    return Val::Place(t, ty);
                }
                Val::Place(place, ty)
            }
            Some(GlobalName::View(sid)) => Val::View(id.name.clone(), sid),
            Some(GlobalName::ResourceArray(..)) => {
                self.error(
                    Diagnostic::error(
                        "E0211",
                        id.span,
                        format!("the resource array `{}` is used whole; pass or use one element (`{}[0]`)", id.name, id.name),
                    )
                    .with_label("resource array"),
                );
                Val::Poison
            }
            Some(GlobalName::Enum(v)) => Val::Value(
                cx.push(ExprKind::Literal(ir::Literal::Int(v)), Type::INT, id.span),
                Type::INT,
            ),
            Some(GlobalName::Builtin(i)) => {
                let v = self.builtin_constant(i, id.span);
                Val::Value(
                    cx.push(ExprKind::Literal(ir::Literal::Uint(v)), Type::UINT, id.span),
                    Type::UINT,
                )
            }
            Some(GlobalName::Const(c)) => {
                if self.expanding.contains(&c) {
                    self.error(
                        Diagnostic::error(
                            "E0229",
                            id.span,
                            format!("`{}` is defined in terms of itself", id.name),
                        )
                        .with_label("used in its own initializer"),
                    );
                    return Val::Poison;
                }
                let decl = self.consts[c].clone();
                self.expanding.push(c);
                cx.global_only += 1;
                let ns = std::mem::replace(&mut self.cur_ns, decl.ns.clone());
                let v = self.value(cx, decl.init);
                self.cur_ns = ns;
                cx.global_only -= 1;
                self.expanding.pop();
                match v.and_then(|v| self.coerce(cx, v, &decl.ty, decl.span)) {
                    Some(v) => Val::Value(v, decl.ty),
                    None => Val::Poison,
                }
            }
            None => {
                if self.lookup_functions(&id.name).is_some() {
                    self.error(
                        Diagnostic::error(
                            "E0230",
                            id.span,
                            format!("`{}` is a function; call it with `(…)`", id.name),
                        )
                        .with_label("function used as a value"),
                    );
                    return Val::Poison;
                }
                let visible = if cx.global_only > 0 {
                    Vec::new()
                } else {
                    cx.visible_names()
                };
                self.unknown_name(id, visible);
                Val::Poison
            }
        }
    }

    fn value_in_block(
        &mut self,
        cx: &mut FnCx,
        e: &ast::Expr,
    ) -> (Option<(ExprId, Type)>, ir::Block) {
        cx.blocks.push(Vec::new());
        let v = self.value(cx, e);
        (v, cx.blocks.pop().unwrap_or_default())
    }

    /// Lowers an expression that must produce a scalar or vector value.
    pub(crate) fn value(&mut self, cx: &mut FnCx, e: &ast::Expr) -> Option<(ExprId, Type)> {
        let v = self.expr(cx, e);
        self.use_value(cx, v, e.span)
    }

    /// Lowers an expression converted to `uint` (the 32-bit arguments of the DXR calls).
    pub(crate) fn uint_arg(&mut self, cx: &mut FnCx, e: &ast::Expr) -> Option<ExprId> {
        self.value(cx, e)
            .and_then(|v| self.coerce(cx, v, &Type::UINT, e.span))
    }

    pub(crate) fn use_value(
        &mut self,
        cx: &mut FnCx,
        v: Val,
        span: Span,
    ) -> Option<(ExprId, Type)> {
        match v {
            Val::View(name, _) => {
                self.error(
                    Diagnostic::error(
                        "E0220",
                        span,
                        format!("`{name}` is a ConstantBuffer: read its members (`{name}.member`)"),
                    )
                    .with_label("not a value"),
                );
                None
            }
            Val::Value(id, ty) => Some((id, ty)),
            Val::Place(p, ty) if ty.is_value() => {
                Some((cx.push(ExprKind::Load(p), ty.clone(), span), ty))
            }
            Val::Place(_, ty) => {
                self.error(
                    Diagnostic::error(
                        "E0220",
                        span,
                        format!(
                            "expected a scalar or vector value, found `{}`",
                            self.type_str(&ty)
                        ),
                    )
                    .with_label("not a value"),
                );
                None
            }
            Val::Texel(g, coord, ty) => Some((
                cx.push(ExprKind::TextureLoad(g, coord), ty.clone(), span),
                ty,
            )),
            Val::Bits(p, b) => Some(self.read_bits(cx, p, b, span)),
            Val::Void => {
                self.error(
                    Diagnostic::error("E0220", span, "this call returns nothing (`void`)")
                        .with_label("no value"),
                );
                None
            }
            Val::Poison => None,
        }
    }
}
