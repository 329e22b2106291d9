//! Expressions: typing with HLSL's implicit conversions, and lowering to IR expression trees.

use crate::{GlobalName, Sema};
use dxr_diag::{suggest, Diagnostic, Span};
use dxr_ir::{self as ir, ExprId, ExprKind, ScalarKind, Type};
use dxr_syntax::ast;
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
            } => ExprKind::Gather {
                texture,
                sampler,
                uv: self.clone_expr(uv),
                channel,
            },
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

fn rank(k: ScalarKind) -> u8 {
    match k {
        ScalarKind::Bool | ScalarKind::Int => 1,
        ScalarKind::Uint => 2,
        ScalarKind::Int64 => 3,
        ScalarKind::Uint64 => 4,
        ScalarKind::Float => 5,
        ScalarKind::Double => 6,
    }
}

/// The usual arithmetic conversions of C: bool and int → int, with uint → uint, then int64_t,
/// uint64_t, float, double.
pub(crate) fn common_kind(a: ScalarKind, b: ScalarKind) -> ScalarKind {
    let k = if rank(a) >= rank(b) { a } else { b };
    if k == ScalarKind::Bool {
        ScalarKind::Int
    } else {
        k
    }
}

/// `_m01` (zero-based) or `_12` (one-based) → (row, column).
fn matrix_element(name: &str) -> Option<(u8, u8)> {
    let b = name.as_bytes();
    let digit = |c: u8| c.is_ascii_digit().then(|| c - b'0');
    match b {
        [b'_', b'm', r, c] => Some((digit(*r)?, digit(*c)?)),
        [b'_', r, c] => Some((digit(*r)?.checked_sub(1)?, digit(*c)?.checked_sub(1)?)),
        _ => None,
    }
}

/// `_m00_m11…` or `_11_22…`: one to four elements in one numbering style.
fn matrix_elements(name: &str) -> Option<Vec<(u8, u8)>> {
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

fn swizzle_pattern(name: &str) -> Option<Vec<u8>> {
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

fn binop(op: ast::BinOp) -> ir::BinaryOp {
    use ast::BinOp as A;
    use ir::BinaryOp as B;
    match op {
        A::Add => B::Add,
        A::Sub => B::Sub,
        A::Mul => B::Mul,
        A::Div => B::Div,
        A::Rem => B::Rem,
        A::Shl => B::Shl,
        A::Shr => B::Shr,
        A::BitAnd => B::And,
        A::BitOr => B::Or,
        A::BitXor => B::Xor,
        A::LogAnd => B::LogicalAnd,
        A::LogOr => B::LogicalOr,
        A::Eq => B::Eq,
        A::Ne => B::Ne,
        A::Lt => B::Lt,
        A::Gt => B::Gt,
        A::Le => B::Le,
        A::Ge => B::Ge,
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
                    Some((id, ty)) => Val::Value(id, ty),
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
                    self.facts[cx.id.0 as usize]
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
                let v = dxr_abi::CONSTANTS[i as usize].1;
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
                let v = self.value(cx, decl.init);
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
    ) -> ir::Place {
        if matches!(p.root, ir::PlaceRoot::Global(_)) && p.path.is_empty() {
            return p;
        }
        let stored = cx.push(ExprKind::Load(p), Type::UINT, span);
        let one = cx.push(ExprKind::Literal(ir::Literal::Uint(1)), Type::UINT, span);
        let index = cx.push(
            ExprKind::Binary(ir::BinaryOp::Sub, stored, one),
            Type::UINT,
            span,
        );
        let count = self.binding_slots();
        let g = self.bind_alias(
            cx,
            "(resource in memory)".into(),
            rt,
            (0, count),
            index,
            span,
        );
        ir::Place::root(ir::PlaceRoot::Global(g))
    }

    /// A resource global whose binding slot is chosen at run time: `first + index` among
    /// `count` slots (out of range: the null descriptor), bound when the statement runs.
    fn bind_alias(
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

    fn value_in_block(
        &mut self,
        cx: &mut FnCx,
        e: &ast::Expr,
    ) -> (Option<(ExprId, Type)>, ir::Block) {
        cx.blocks.push(Vec::new());
        let v = self.value(cx, e);
        (v, cx.blocks.pop().unwrap_or_default())
    }

    /// `a && b` / `a || b`. When `b` needs statements (calls, side effects), it runs only when
    /// `a` does not decide the result (HLSL 2021 short-circuit); a pure `b` stays one expression.
    fn short_circuit(
        &mut self,
        cx: &mut FnCx,
        and: bool,
        a: &ast::Expr,
        b: &ast::Expr,
        span: Span,
    ) -> Val {
        let va = self.value(cx, a);
        let (vb, block) = self.value_in_block(cx, b);
        let (Some(va), Some(vb)) = (va, vb) else {
            return Val::Poison;
        };
        let op = if and {
            ir::BinaryOp::LogicalAnd
        } else {
            ir::BinaryOp::LogicalOr
        };
        if block.is_empty() {
            return match self.binary(cx, op, va, vb, span) {
                Some((id, ty)) => Val::Value(id, ty),
                None => Val::Poison,
            };
        }
        if va.1.components() != Some(1) || vb.1.components() != Some(1) {
            self.error(
                Diagnostic::error(
                    "E0222",
                    span,
                    "`&&` and `||` need scalar operands (HLSL 2021); use `and()`/`or()` for vectors",
                )
                .with_label("vector operand"),
            );
            return Val::Poison;
        }
        let Some(ca) = self.coerce(cx, va, &Type::BOOL, span) else {
            return Val::Poison;
        };
        let t = ir::Place::root(ir::PlaceRoot::Local(cx.temp(Type::BOOL)));
        cx.emit(ir::Stmt::Store(t.clone(), ca), span);
        cx.blocks.push(block);
        if let Some(cb) = self.coerce(cx, vb, &Type::BOOL, span) {
            cx.emit(ir::Stmt::Store(t.clone(), cb), span);
        }
        let block = cx.blocks.pop().unwrap_or_default();
        let cond = cx.push(ExprKind::Load(t.clone()), Type::BOOL, span);
        let stmt = if and {
            ir::Stmt::If(cond, block, Vec::new())
        } else {
            ir::Stmt::If(cond, Vec::new(), block)
        };
        cx.emit(stmt, span);
        Val::Place(t, Type::BOOL)
    }

    /// Lowers an expression that must produce a scalar or vector value.
    pub(crate) fn value(&mut self, cx: &mut FnCx, e: &ast::Expr) -> Option<(ExprId, Type)> {
        let v = self.expr(cx, e);
        self.use_value(cx, v, e.span)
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

    /// The common type of two value types (for `?:`), following the arithmetic conversions.
    fn unify(&mut self, a: &Type, b: &Type, span: Span) -> Option<Type> {
        let (ka, kb) = (a.scalar_kind()?, b.scalar_kind()?);
        let (na, nb) = (a.components()?, b.components()?);
        let n = if na == 1 {
            nb
        } else if nb == 1 {
            na
        } else {
            if na != nb {
                self.truncation_warning(span);
            }
            na.min(nb)
        };
        let k = if ka == kb { ka } else { common_kind(ka, kb) };
        Some(Type::vec(k, n))
    }

    fn truncation_warning(&mut self, span: Span) {
        self.error(
            Diagnostic::warning("W0001", span, "implicit truncation of vector type")
                .with_label("the extra components are dropped"),
        );
    }

    /// Implicit conversion of a value to `to` (splat, truncation, scalar conversion).
    pub(crate) fn coerce(
        &mut self,
        cx: &mut FnCx,
        (id, from): (ExprId, Type),
        to: &Type,
        span: Span,
    ) -> Option<ExprId> {
        self.convert(cx, (id, from), to, span, false)
    }

    fn convert(
        &mut self,
        cx: &mut FnCx,
        (id, from): (ExprId, Type),
        to: &Type,
        span: Span,
        explicit: bool,
    ) -> Option<ExprId> {
        if &from == to {
            return Some(id);
        }
        if from.matrix_dims().is_some() || to.matrix_dims().is_some() {
            return self.convert_matrix(cx, (id, from), to, span, explicit);
        }
        let (Some(kf), Some(nf), Some(kt), Some(nt)) = (
            from.scalar_kind(),
            from.components(),
            to.scalar_kind(),
            to.components(),
        ) else {
            self.error(
                Diagnostic::error(
                    "E0220",
                    span,
                    format!(
                        "mismatched types: expected `{}`, found `{}`",
                        self.type_str(to),
                        self.type_str(&from)
                    ),
                )
                .with_label(format!("expected `{}`", self.type_str(to))),
            );
            return None;
        };
        // Shape first, then the scalar kind.
        let mut cur = (id, from.clone());
        if nf != nt {
            if nf == 1 {
                let ty = Type::vec(kf, nt);
                cur = (cx.push(ExprKind::Splat(cur.0), ty.clone(), span), ty);
            } else if nf > nt {
                if !explicit {
                    self.truncation_warning(span);
                }
                let ty = Type::vec(kf, nt);
                let pat = (0..nt).collect();
                cur = (cx.push(ExprKind::Swizzle(cur.0, pat), ty.clone(), span), ty);
            } else {
                self.error(
                    Diagnostic::error(
                        "E0220",
                        span,
                        format!(
                            "cannot convert `{}` to `{}`: vectors never grow implicitly",
                            self.type_str(&from),
                            self.type_str(to)
                        ),
                    )
                    .with_label(format!("expected `{}`", self.type_str(to))),
                );
                return None;
            }
        }
        if kf != kt {
            if kt == ScalarKind::Double {
                if let Some(v) = cx.wide_literals.get(&cur.0).copied() {
                    let lit = cx.push(
                        ExprKind::Literal(ir::Literal::Double(v)),
                        Type::Scalar(kt),
                        span,
                    );
                    cur = if nt == 1 {
                        (lit, to.clone())
                    } else {
                        (cx.push(ExprKind::Splat(lit), to.clone(), span), to.clone())
                    };
                    return Some(cur.0);
                }
            }
            if !explicit
                && kf.size() > kt.size()
                && kf.is_float() == kt.is_float()
                && kt != ScalarKind::Bool
            {
                self.error(
                    Diagnostic::warning(
                        "W0002",
                        span,
                        format!(
                            "implicit conversion from `{}` to `{}` may lose data",
                            kf.name(),
                            kt.name()
                        ),
                    )
                    .with_label(
                        "a conversion from a larger type; cast explicitly if that is intended",
                    ),
                );
            } else if !explicit && kf.is_float() && kt.is_integer() {
                self.error(
                    Diagnostic::warning(
                        "W0002",
                        span,
                        format!(
                            "implicit conversion from `float` to `{}` may lose data",
                            kt.name()
                        ),
                    )
                    .with_label("the fraction is dropped; cast explicitly if that is intended"),
                );
            }
            cur = (
                cx.push(ExprKind::Convert(cur.0), to.clone(), span),
                to.clone(),
            );
        }
        Some(cur.0)
    }

    fn convert_matrix(
        &mut self,
        cx: &mut FnCx,
        (id, from): (ExprId, Type),
        to: &Type,
        span: Span,
        explicit: bool,
    ) -> Option<ExprId> {
        let mismatch = |s: &mut Self| {
            let (ft, tt) = (s.type_str(&from), s.type_str(to));
            s.error(
                Diagnostic::error("E0220", span, format!("cannot convert `{ft}` to `{tt}`"))
                    .with_label(format!("expected `{tt}`")),
            );
            None
        };
        match (&from, to) {
            (Type::Scalar(kf), Type::Matrix(kt, _, _)) => {
                let s = if kf != kt {
                    cx.push(ExprKind::Convert(id), Type::Scalar(*kt), span)
                } else {
                    id
                };
                Some(cx.push(ExprKind::Splat(s), to.clone(), span))
            }
            (Type::Matrix(kf, r1, c1), Type::Matrix(kt, r2, c2)) if r2 <= r1 && c2 <= c1 => {
                let mut cur = id;
                if (r1, c1) != (r2, c2) {
                    if !explicit {
                        self.truncation_warning(span);
                    }
                    cur = cx.push(
                        ExprKind::MatrixResize(cur),
                        Type::Matrix(*kf, *r2, *c2),
                        span,
                    );
                }
                if kf != kt {
                    cur = cx.push(ExprKind::Convert(cur), to.clone(), span);
                }
                Some(cur)
            }
            _ => mismatch(self),
        }
    }

    fn unary(&mut self, cx: &mut FnCx, op: ast::UnOp, a: &ast::Expr, span: Span) -> Val {
        use ast::UnOp as U;
        match op {
            U::PreInc | U::PreDec | U::PostInc | U::PostDec => {
                let add = matches!(op, U::PreInc | U::PostInc);
                let target = self.expr(cx, a);
                if let Val::Bits(p, b) = target {
                    // `flags.count++`: read, add one, write back; the value as for a variable.
                    let pc = cx.clone_place(&p);
                    let (old, ty) = self.read_bits(cx, pc, b, span);
                    let one = cx.push(ExprKind::Literal(ir::Literal::Int(1)), Type::INT, span);
                    let bop = if add {
                        ir::BinaryOp::Add
                    } else {
                        ir::BinaryOp::Sub
                    };
                    let Some(new) = self.binary(cx, bop, (old, ty.clone()), (one, Type::INT), span)
                    else {
                        return Val::Poison;
                    };
                    let Some(newu) = self.coerce(cx, new, &Type::UINT, span) else {
                        return Val::Poison;
                    };
                    let pc = cx.clone_place(&p);
                    self.write_bits(cx, pc, b, newu, span);
                    if matches!(op, U::PostInc | U::PostDec) {
                        return Val::Value(old, ty);
                    }
                    return Val::Bits(p, b);
                }
                let Val::Place(p, ty) = target else {
                    if !matches!(target, Val::Poison) {
                        self.error(
                            Diagnostic::error("E0226", a.span, "cannot increment this expression")
                                .with_label("not a variable"),
                        );
                    }
                    return Val::Poison;
                };
                if !self.writable(&p, a.span) || !ty.is_value() {
                    return Val::Poison;
                }
                let old = {
                    let pc = cx.clone_place(&p);
                    cx.push(ExprKind::Load(pc), ty.clone(), span)
                };
                let k = ty.scalar_kind().unwrap_or(ScalarKind::Int);
                let one = match k {
                    ScalarKind::Float => ir::Literal::Float(1.0),
                    ScalarKind::Uint => ir::Literal::Uint(1),
                    ScalarKind::Int64 => ir::Literal::Int64(1),
                    ScalarKind::Uint64 => ir::Literal::Uint64(1),
                    ScalarKind::Double => ir::Literal::Double(1.0),
                    _ => ir::Literal::Int(1),
                };
                let one_ty = Type::Scalar(if k == ScalarKind::Bool {
                    ScalarKind::Int
                } else {
                    k
                });
                let one = cx.push(ExprKind::Literal(one), one_ty.clone(), span);
                let bop = if add {
                    ir::BinaryOp::Add
                } else {
                    ir::BinaryOp::Sub
                };
                let Some(new) = self.binary(cx, bop, (old, ty.clone()), (one, one_ty), span) else {
                    return Val::Poison;
                };
                let Some(new) = self.coerce(cx, new, &ty, span) else {
                    return Val::Poison;
                };
                if matches!(op, U::PostInc | U::PostDec) {
                    // The value of `x++` is the old value: keep it in a temporary.
                    let t = cx.temp(ty.clone());
                    let old = {
                        let pc = cx.clone_place(&p);
                        cx.push(ExprKind::Load(pc), ty.clone(), span)
                    };
                    cx.emit(
                        ir::Stmt::Store(ir::Place::root(ir::PlaceRoot::Local(t)), old),
                        span,
                    );
                    cx.emit(ir::Stmt::Store(p, new), span);
                    Val::Place(ir::Place::root(ir::PlaceRoot::Local(t)), ty)
                } else {
                    let pc = cx.clone_place(&p);
                    cx.emit(ir::Stmt::Store(p, new), span);
                    Val::Place(pc, ty)
                }
            }
            U::Plus => self.expr(cx, a),
            U::Neg | U::Not | U::BitNot => {
                let va = self.expr(cx, a);
                let symbol = match op {
                    U::Neg => "-",
                    U::Not => "!",
                    _ => "~",
                };
                if let Some(v) = self.struct_operator(cx, &va, symbol, &[], span) {
                    return v;
                }
                let Some((v, ty)) = self.use_value(cx, va, a.span) else {
                    return Val::Poison;
                };
                let k = ty.scalar_kind().unwrap_or(ScalarKind::Int);
                if let Type::Matrix(..) = ty {
                    if op != U::Neg {
                        self.error(
                            Diagnostic::error("E0221", span, "only `-` applies to matrices")
                                .with_label(format!("found `{}`", self.type_str(&ty))),
                        );
                        return Val::Poison;
                    }
                    return Val::Value(
                        cx.push(ExprKind::Unary(ir::UnaryOp::Neg, v), ty.clone(), span),
                        ty,
                    );
                }
                let n = ty.components().unwrap_or(1);
                let (op, rt) = match op {
                    U::Neg => (
                        ir::UnaryOp::Neg,
                        Type::vec(
                            if k == ScalarKind::Bool {
                                ScalarKind::Int
                            } else {
                                k
                            },
                            n,
                        ),
                    ),
                    U::Not => (ir::UnaryOp::Not, Type::vec(ScalarKind::Bool, n)),
                    _ => {
                        if k.is_float() {
                            self.error(
                                Diagnostic::error("E0221", span, "`~` needs an integer operand")
                                    .with_label(format!("found `{}`", self.type_str(&ty))),
                            );
                            return Val::Poison;
                        }
                        (
                            ir::UnaryOp::BitNot,
                            Type::vec(
                                if k == ScalarKind::Bool {
                                    ScalarKind::Int
                                } else {
                                    k
                                },
                                n,
                            ),
                        )
                    }
                };
                let Some(v) = self.coerce(cx, (v, ty), &rt, span) else {
                    return Val::Poison;
                };
                let wide = cx.wide_literals.get(&v).copied();
                let id = cx.push(ExprKind::Unary(op, v), rt.clone(), span);
                if let (Some(w), ir::UnaryOp::Neg) = (wide, op) {
                    cx.wide_literals.insert(id, -w);
                }
                Val::Value(id, rt)
            }
        }
    }

    /// Types and lowers a binary operator with HLSL's conversions.
    pub(crate) fn binary(
        &mut self,
        cx: &mut FnCx,
        op: ir::BinaryOp,
        a: (ExprId, Type),
        b: (ExprId, Type),
        span: Span,
    ) -> Option<(ExprId, Type)> {
        use ir::BinaryOp as B;
        if a.1.matrix_dims().is_some() || b.1.matrix_dims().is_some() {
            // Matrix arithmetic is componentwise (`M1 * M2` is not a matrix product).
            let dims =
                a.1.matrix_dims()
                    .or(b.1.matrix_dims())
                    .expect("one is a matrix");
            let ok_shape = |t: &Type| {
                t.matrix_dims().is_none_or(|d| d == dims) && t.matrix_dims().is_some()
                    || t.components() == Some(1)
            };
            let arith = matches!(op, B::Add | B::Sub | B::Mul | B::Div | B::Rem);
            if !arith || !ok_shape(&a.1) || !ok_shape(&b.1) {
                let (ta, tb) = (self.type_str(&a.1), self.type_str(&b.1));
                self.error(
                    Diagnostic::error(
                        "E0221",
                        span,
                        format!(
                            "operator `{}` cannot be applied to `{ta}` and `{tb}`",
                            op.name()
                        ),
                    )
                    .with_label(
                        "matrices take + - * / % with a matrix of the same shape or a scalar",
                    ),
                );
                return None;
            }
            let k = common_kind(a.1.scalar_kind()?, b.1.scalar_kind()?);
            let t = Type::Matrix(k, dims.0, dims.1);
            let x = self.coerce(cx, a, &t, span)?;
            let y = self.coerce(cx, b, &t, span)?;
            return Some((cx.push(ExprKind::Binary(op, x, y), t.clone(), span), t));
        }
        let (Some(ka), Some(kb), Some(na), Some(nb)) = (
            a.1.scalar_kind(),
            b.1.scalar_kind(),
            a.1.components(),
            b.1.components(),
        ) else {
            let bad = if a.1.is_value() { &b.1 } else { &a.1 };
            self.error(
                Diagnostic::error(
                    "E0221",
                    span,
                    format!(
                        "operator `{}` cannot be applied to `{}`",
                        op.name(),
                        self.type_str(bad)
                    ),
                )
                .with_label("needs scalar or vector operands"),
            );
            return None;
        };
        let n = if na == 1 {
            nb
        } else if nb == 1 {
            na
        } else {
            if na != nb {
                self.truncation_warning(span);
            }
            na.min(nb)
        };
        let (operand_kind, result_kind) = match op {
            B::LogicalAnd | B::LogicalOr => {
                if n != 1 {
                    self.error(
                        Diagnostic::error(
                            "E0222",
                            span,
                            "`&&` and `||` need scalar operands (HLSL 2021); use `and()`/`or()` for vectors",
                        )
                        .with_label("vector operand"),
                    );
                    return None;
                }
                (ScalarKind::Bool, ScalarKind::Bool)
            }
            B::Eq | B::Ne | B::Lt | B::Le | B::Gt | B::Ge => {
                (common_kind(ka, kb), ScalarKind::Bool)
            }
            B::And | B::Or | B::Xor | B::Shl | B::Shr => {
                if ka.is_float() || kb.is_float() {
                    self.error(
                        Diagnostic::error(
                            "E0221",
                            span,
                            format!("operator `{}` needs integer operands", op.name()),
                        )
                        .with_label("float operand"),
                    );
                    return None;
                }
                // Shifts keep the left operand's type, as in C.
                let k = if matches!(op, B::Shl | B::Shr) {
                    common_kind(ka, ka)
                } else {
                    common_kind(ka, kb)
                };
                (k, k)
            }
            _ => {
                let k = common_kind(ka, kb);
                (k, k)
            }
        };
        let ot = Type::vec(operand_kind, n);
        let a = self.coerce(cx, a, &ot, span)?;
        let b = self.coerce(cx, b, &ot, span)?;
        let rt = Type::vec(result_kind, n);
        Some((cx.push(ExprKind::Binary(op, a, b), rt.clone(), span), rt))
    }

    /// Whether a place may be written; reports when not.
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
    fn assign_matrix_elements(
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
                    return match self.expr(cx, rhs) {
                        Val::View(..) => {
                            self.error(
                                Diagnostic::error(
                                    "E0220",
                                    rhs.span,
                                    "a ConstantBuffer cannot be copied whole yet",
                                )
                                .with_label("copy its members"),
                            );
                            Val::Poison
                        }
                        Val::Place(src, sty) if sty == ty => {
                            let pc = cx.clone_place(&p);
                            cx.emit(ir::Stmt::Copy(p, src), span);
                            Val::Place(pc, ty)
                        }
                        Val::Poison => Val::Poison,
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
    fn field_index(&mut self, sid: ir::StructId, name: &ast::Ident) -> Option<usize> {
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

    fn member(&mut self, cx: &mut FnCx, base: Val, name: &ast::Ident, span: Span) -> Val {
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
            return match base {
                Val::Place(mut p, _) if n > 1 => {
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

    /// `textures[2]`: the element's own binding; `textures[i]`: an alias bound at run time.
    /// An unbounded array's size comes from the run, so a constant index past it is not an
    /// error there: it selects the null descriptor like a run-time one.
    fn resource_element(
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

    fn index(&mut self, cx: &mut FnCx, base: Val, index: &ast::Expr, span: Span) -> Val {
        // A buffer or texture held in a struct field or local: through an alias bound to it.
        let base = match base {
            Val::Place(p, Type::Resource(rt))
                if !(matches!(p.root, ir::PlaceRoot::Global(_)) && p.path.is_empty()) =>
            {
                let q = self.materialize_resource(cx, p, &rt, span);
                Val::Place(q, Type::Resource(rt))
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
    fn index_vector(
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

    fn construct(
        &mut self,
        cx: &mut FnCx,
        t: &ast::TypeRef,
        args: &[ast::Expr],
        span: Span,
    ) -> Val {
        let Some(ty) = self.resolve_type(t) else {
            for a in args {
                let _ = self.expr(cx, a);
            }
            return Val::Poison;
        };
        let n = match &ty {
            Type::Matrix(_, r, c) => Some(r * c),
            t => t.components(),
        };
        let (Some(k), Some(n)) = (ty.scalar_kind(), n) else {
            self.error(
                Diagnostic::error(
                    "E0232",
                    span,
                    format!("`{}` cannot be constructed with `(…)`", self.type_str(&ty)),
                )
                .with_label("use an initializer list in a declaration"),
            );
            return Val::Poison;
        };
        let mut parts = Vec::new();
        let mut count = 0u8;
        let mut ok = true;
        for a in args {
            let Some((v, vt)) = self.value(cx, a) else {
                ok = false;
                continue;
            };
            let c = vt.components().unwrap_or(1);
            count = count.saturating_add(c);
            // A constructor names its type: its conversions are explicit (no W0002), as DXC.
            match self.convert(cx, (v, vt), &Type::vec(k, c), a.span, true) {
                Some(v) => parts.push(v),
                None => ok = false,
            }
        }
        if !ok {
            return Val::Poison;
        }
        if count != n {
            self.error(
                Diagnostic::error(
                    "E0233",
                    span,
                    format!(
                        "`{}` needs {n} component{}, found {count}",
                        self.type_str(&ty),
                        if n == 1 { "" } else { "s" }
                    ),
                )
                .with_label("wrong number of components"),
            );
            return Val::Poison;
        }
        if parts.len() == 1 {
            return Val::Value(parts[0], ty);
        }
        Val::Value(cx.push(ExprKind::Compose(parts), ty.clone(), span), ty)
    }

    fn cast(&mut self, cx: &mut FnCx, t: &ast::TypeRef, a: &ast::Expr, span: Span) -> Val {
        let Some(ty) = self.resolve_type(t) else {
            let _ = self.expr(cx, a);
            return Val::Poison;
        };
        let Some(v) = self.value(cx, a) else {
            return Val::Poison;
        };
        if matches!(ty, Type::Struct(_) | Type::Array(..)) && v.1.components() == Some(1) {
            // `(S)0`: every scalar of the struct gets the value.
            let t = cx.temp(ty.clone());
            let root = ir::Place::root(ir::PlaceRoot::Local(t));
            for (leaf, lty) in crate::stmt::leaves(&self.module, cx, root.clone(), &ty) {
                let c = cx.clone_expr(v.0);
                let Some(x) = self.convert(cx, (c, v.1.clone()), &lty, span, true) else {
                    return Val::Poison;
                };
                cx.emit(ir::Stmt::Store(leaf, x), span);
            }
            return Val::Place(root, ty);
        }
        if !ty.is_value() {
            self.error(
                Diagnostic::error(
                    "E0211",
                    span,
                    format!("casts to `{}` are not supported yet", self.type_str(&ty)),
                )
                .with_label("only scalar and vector casts, and `(Struct)scalar`"),
            );
            return Val::Poison;
        }
        match self.convert(cx, v, &ty, span, true) {
            Some(id) => Val::Value(id, ty),
            None => Val::Poison,
        }
    }
}

impl Sema<'_> {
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
}
