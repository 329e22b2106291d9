//! Function bodies: statements, local declarations and initializer lists.

use crate::expr::{FnCx, ScopeVar, Val};
use crate::Sema;
use dxr_diag::{Diagnostic, Span};
use dxr_ir::{self as ir, ExprKind, Type};
use dxr_syntax::ast;

impl Sema<'_> {
    pub(crate) fn lower_function(
        &mut self,
        id: ir::FuncId,
        f: &ast::FunctionDecl,
        this: Option<ir::StructId>,
    ) {
        let func = std::mem::take(&mut self.module.functions[id.0 as usize]);
        let mut cx = FnCx::new(id, func);
        self.local_consts.clear();
        cx.this_struct = this;
        cx.resource_aliases = std::mem::take(&mut self.current_aliases);
        let errors_before = self.diags.iter().filter(|d| d.is_error()).count();
        if let Some(body) = &f.body {
            for s in &body.stmts {
                self.stmt(&mut cx, s);
            }
        }
        let mut func = cx.func;
        func.body = cx.blocks.pop().unwrap_or_default();
        // A body that already failed (or lost statements to a syntax error) says nothing reliable
        // about its returns.
        let clean = self.diags.iter().filter(|d| d.is_error()).count() == errors_before
            && !f.body.as_ref().is_some_and(|b| has_error_stmt(&b.stmts))
            && !func.params.iter().any(|p| p.ty == Type::Void);
        let returns = |b: &ast::Block| stmts_return(&b.stmts);
        if clean
            && func.ret != Type::Void
            && !ends_in_return(&func.body)
            && !f.body.as_ref().is_some_and(returns)
        {
            self.error(
                Diagnostic::error(
                    "E0238",
                    f.name.span,
                    format!(
                        "`{}` may reach its end without returning a value",
                        f.name.name
                    ),
                )
                .with_label("missing `return`"),
            );
        }
        self.module.functions[id.0 as usize] = func;
    }

    /// Lowers the initializers of `static` globals into one function that every entry runs
    /// first. Globals without an initializer stay zero. A `static const` aggregate whose
    /// initializer computes constants only (literals, arithmetic, math, other constants) goes
    /// into the constant block instead, computed once when the library is compiled: a lookup
    /// table then costs nothing per invocation.
    pub(crate) fn lower_static_init(&mut self) {
        let inits = std::mem::take(&mut self.static_inits);
        if inits.iter().any(|i| i.2.is_some()) {
            let (mut consts, mut statics) = (
                self.init_function("$const_init", inits[0].3),
                self.init_function("$static_init", inits[0].3),
            );
            let (mut any_const, mut any_static) = (false, false);
            for (g, ty, init, _, ns) in &inits {
                let Some(init) = init else { continue };
                self.cur_ns = ns.clone();
                let place = ir::Place::root(ir::PlaceRoot::Global(*g));
                if self.const_statics.contains(g) {
                    // Lowered into the constant initializer first; kept there if it is pure.
                    let (stmts, diags) = (consts.blocks[0].len(), self.diags.len());
                    let (exprs, locals) = (consts.func.exprs.len(), consts.func.locals.len());
                    self.initialize(&mut consts, place.clone(), ty, init);
                    let errors = self.diags[diags..].iter().any(|d| d.is_error());
                    let pure =
                        constant_stmts(&self.module, &consts.func, *g, &consts.blocks[0][stmts..]);
                    if pure || errors {
                        let offset = self
                            .module
                            .constants_size
                            .next_multiple_of(self.module.align_of(ty));
                        self.module.constants_size = offset + self.module.size_of(ty).max(4);
                        // Stores of constants only: the values go into the image, and their
                        // statements and expressions are dropped (a table is data).
                        if !errors
                            && fold_into_image(
                                &mut self.module,
                                &consts.func,
                                ty,
                                offset,
                                &consts.blocks[0][stmts..],
                            )
                        {
                            consts.blocks[0].truncate(stmts);
                            consts.func.exprs.truncate(exprs);
                            consts.func.locals.truncate(locals);
                            consts.wide_literals.retain(|id, _| (id.0 as usize) < exprs);
                        }
                        self.module.globals[g.0 as usize].kind = ir::GlobalKind::Constant {
                            offset,
                            ty: ty.clone(),
                        };
                        any_const = true;
                        continue;
                    }
                    consts.blocks[0].truncate(stmts);
                    self.diags.truncate(diags);
                }
                self.initialize(&mut statics, place, ty, init);
                any_static = true;
            }
            self.cur_ns.clear();
            // Both functions were appended last (constants, then statics); an unused one is
            // removed again, the statics function taking its place when it is the constants'.
            if !any_static {
                self.module.functions.pop();
                self.facts.pop();
                self.signatures.pop();
            }
            if any_const {
                self.module.const_init = Some(self.finish_init_function(consts));
            } else {
                let at = consts.id.0 as usize;
                self.module.functions.swap_remove(at);
                self.facts.swap_remove(at);
                self.signatures.swap_remove(at);
                statics.id = consts.id;
            }
            if any_static {
                self.module.static_init = Some(self.finish_init_function(statics));
            }
        }
        // The statics block keeps only what each invocation owns.
        let mut size = 0u32;
        for i in 0..self.module.globals.len() {
            if let ir::GlobalKind::Static { ty, .. } = &self.module.globals[i].kind {
                let ty = ty.clone();
                let offset = size.next_multiple_of(self.module.align_of(&ty));
                size = offset + self.module.size_of(&ty).max(4);
                self.module.globals[i].kind = ir::GlobalKind::Static { offset, ty };
            }
        }
        self.module.statics_size = size;
    }

    fn init_function(&mut self, name: &str, span: Span) -> FnCx {
        let id = ir::FuncId(self.module.functions.len() as u32);
        self.module.functions.push(ir::Function {
            name: name.into(),
            params: vec![],
            ret: Type::Void,
            locals: vec![],
            exprs: vec![],
            body: vec![],
            span,
        });
        self.facts.push(crate::FunctionFacts::default());
        // Signatures are indexed by function id: the hidden init functions need one too.
        self.signatures.push(crate::Signature {
            defaults: Vec::new(),
            params: Vec::new(),
            ret: Type::Void,
            span,
        });
        let func = std::mem::take(&mut self.module.functions[id.0 as usize]);
        FnCx::new(id, func)
    }

    fn finish_init_function(&mut self, mut cx: FnCx) -> ir::FuncId {
        let mut func = std::mem::take(&mut cx.func);
        func.body = cx.blocks.pop().unwrap_or_default();
        self.module.functions[cx.id.0 as usize] = func;
        cx.id
    }

    fn block(&mut self, cx: &mut FnCx, stmts: &[ast::Stmt]) -> ir::Block {
        cx.blocks.push(Vec::new());
        cx.scopes.push(Default::default());
        for s in stmts {
            self.stmt(cx, s);
        }
        cx.scopes.pop();
        cx.blocks.pop().unwrap_or_default()
    }

    fn sub_stmt(&mut self, cx: &mut FnCx, s: &ast::Stmt) -> ir::Block {
        match &s.kind {
            ast::StmtKind::Block(b) => self.block(cx, &b.stmts),
            _ => self.block(cx, std::slice::from_ref(s)),
        }
    }

    /// `if (!cond) break;` for loop headers.
    fn break_unless(&mut self, cx: &mut FnCx, cond: &ast::Expr) -> Option<(ir::Stmt, Span)> {
        let c = self.condition(cx, cond)?;
        let not = cx.push(ExprKind::Unary(ir::UnaryOp::Not, c), Type::BOOL, cond.span);
        Some((
            ir::Stmt::If(not, vec![(ir::Stmt::Break, cond.span)], vec![]),
            cond.span,
        ))
    }

    fn condition(&mut self, cx: &mut FnCx, e: &ast::Expr) -> Option<ir::ExprId> {
        let v = self.value(cx, e)?;
        if v.1.components() != Some(1) {
            self.error(
                Diagnostic::error("E0222", e.span, "a condition must be a scalar")
                    .with_label(format!("found `{}`", self.type_str(&v.1))),
            );
            return None;
        }
        self.coerce(cx, v, &Type::BOOL, e.span)
    }

    fn stmt(&mut self, cx: &mut FnCx, s: &ast::Stmt) {
        use ast::StmtKind as S;
        match &s.kind {
            S::Block(b) => {
                let b = self.block(cx, &b.stmts);
                cx.blocks.last_mut().expect("open block").extend(b);
            }
            S::Decl(d) => self.local_decl(cx, d),
            S::Struct(st, vars) => {
                // Declared with the module's structs, under its own name.
                // (Once: a body is lowered again for each template or resource instance.)
                if self.lookup_type(&st.name.name).is_none() {
                    self.declare_struct(st);
                }
                if let Some(v) = vars {
                    self.local_decl(cx, v);
                }
            }
            S::Expr(e) => {
                let _ = self.expr(cx, e);
            }
            S::If(c, t, e) => {
                let c = self.condition(cx, c);
                let t = self.sub_stmt(cx, t);
                let e = e.as_ref().map(|e| self.sub_stmt(cx, e)).unwrap_or_default();
                if let Some(c) = c {
                    cx.emit(ir::Stmt::If(c, t, e), s.span);
                }
            }
            S::While(c, body) => {
                cx.blocks.push(Vec::new());
                let head = self.break_unless(cx, c);
                let mut pre = cx.blocks.pop().unwrap_or_default();
                cx.breakables.push(false);
                let b = self.sub_stmt(cx, body);
                cx.breakables.pop();
                if let Some(h) = head {
                    pre.push(h);
                    pre.extend(b);
                    cx.emit(ir::Stmt::Loop(pre, vec![]), s.span);
                }
            }
            S::DoWhile(body, c) => {
                cx.breakables.push(false);
                let b = self.sub_stmt(cx, body);
                cx.breakables.pop();
                cx.blocks.push(Vec::new());
                let tail = self.break_unless(cx, c);
                let mut cont = cx.blocks.pop().unwrap_or_default();
                if let Some(t) = tail {
                    cont.push(t);
                    cx.emit(ir::Stmt::Loop(b, cont), s.span);
                }
            }
            S::For(init, c, step, body) => {
                cx.scopes.push(Default::default());
                cx.blocks.push(Vec::new());
                if let Some(i) = init {
                    self.stmt(cx, i);
                }
                cx.blocks.push(Vec::new());
                let head = match c {
                    Some(c) => self.break_unless(cx, c),
                    None => None,
                };
                let mut pre = cx.blocks.pop().unwrap_or_default();
                if let Some(h) = head {
                    pre.push(h);
                }
                cx.blocks.push(Vec::new());
                if let Some(st) = step {
                    let _ = self.expr(cx, st);
                }
                let cont = cx.blocks.pop().unwrap_or_default();
                cx.breakables.push(false);
                let b = self.sub_stmt(cx, body);
                cx.breakables.pop();
                pre.extend(b);
                cx.emit(ir::Stmt::Loop(pre, cont), s.span);
                let outer = cx.blocks.pop().unwrap_or_default();
                cx.scopes.pop();
                cx.blocks.last_mut().expect("open block").extend(outer);
            }
            S::Break | S::Continue => {
                let is_break = matches!(s.kind, S::Break);
                if cx.breakables.is_empty() || (!is_break && !cx.breakables.contains(&false)) {
                    self.error(
                        Diagnostic::error("E0239", s.span, "`break`/`continue` outside of a loop")
                            .with_label("not in a loop"),
                    );
                    return;
                }
                if is_break {
                    cx.emit(ir::Stmt::Break, s.span);
                } else {
                    emit_continue(cx, s.span);
                }
            }
            S::Return(e) => {
                let ret = cx.func.ret.clone();
                match (e, &ret) {
                    (None, Type::Void) => cx.emit(ir::Stmt::Return(None), s.span),
                    (Some(e), Type::Void) => {
                        self.error(
                            Diagnostic::error(
                                "E0240",
                                e.span,
                                "a `void` function cannot return a value",
                            )
                            .with_label("unexpected value"),
                        );
                    }
                    (None, _) => {
                        self.error(
                            Diagnostic::error(
                                "E0240",
                                s.span,
                                format!("this function must return `{}`", self.type_str(&ret)),
                            )
                            .with_label("missing value"),
                        );
                    }
                    (Some(e), t) if t.is_value() => {
                        if let Some(v) = self
                            .value(cx, e)
                            .and_then(|v| self.coerce(cx, v, &ret, e.span))
                        {
                            cx.emit(ir::Stmt::Return(Some(v)), s.span);
                        }
                    }
                    (Some(e), Type::Resource(_)) => {
                        // A resource returns as the binding it names, like a resource local.
                        let t = cx.temp(ret.clone());
                        let place = ir::Place::root(ir::PlaceRoot::Local(t));
                        if let Val::Place(p, _) = self.store_resource(cx, place, &ret, e) {
                            cx.emit(ir::Stmt::ReturnAggregate(p), s.span);
                        }
                    }
                    (Some(e), _) => match self.expr(cx, e) {
                        Val::Place(p, t) if t == ret => {
                            cx.emit(ir::Stmt::ReturnAggregate(p), s.span)
                        }
                        Val::Poison => {}
                        other => {
                            let found = match other {
                                Val::Place(_, t) | Val::Value(_, t) => self.type_str(&t),
                                _ => "no value".to_string(),
                            };
                            self.error(
                                Diagnostic::error(
                                    "E0220",
                                    e.span,
                                    format!(
                                        "this function returns `{}`, found `{found}`",
                                        self.type_str(&ret)
                                    ),
                                )
                                .with_label("wrong return type"),
                            );
                        }
                    },
                }
            }
            S::Discard => {
                self.error(
                    Diagnostic::error(
                        "E0241",
                        s.span,
                        "`discard` is only allowed in pixel shaders",
                    )
                    .with_label("not available in ray-tracing stages"),
                );
            }
            S::Switch(sel, items) => self.switch(cx, sel, items, s.span),
            S::Empty | S::Error => {}
        }
    }

    /// `switch` with C fallthrough, as a one-pass loop (so `break` leaves it):
    /// `t = sel; hit = false; any = t == c1 || …;` then per segment
    /// `if (!hit && (t == ci || …)) hit = true;` (`default:` tests `!any`) and
    /// `if (hit) { segment }`, then `break`.
    fn switch(&mut self, cx: &mut FnCx, sel: &ast::Expr, items: &[ast::SwitchItem], span: Span) {
        let Some(v) = self.value(cx, sel) else {
            return;
        };
        if !v
            .1
            .scalar_kind()
            .is_some_and(|k| k.is_integer() || k == ir::ScalarKind::Bool)
            || v.1.components() != Some(1)
        {
            self.error(
                Diagnostic::error(
                    "E0222",
                    sel.span,
                    "a `switch` selector must be an integer scalar",
                )
                .with_label(format!("found `{}`", self.type_str(&v.1))),
            );
            return;
        }
        let kind = if v.1.scalar_kind() == Some(ir::ScalarKind::Uint) {
            Type::UINT
        } else {
            Type::INT
        };
        let Some(v) = self.coerce(cx, v, &kind, sel.span) else {
            return;
        };
        let t = cx.temp(kind.clone());
        let hit = cx.temp(Type::BOOL);
        let any = cx.temp(Type::BOOL);
        let place = |l: ir::LocalId| ir::Place::root(ir::PlaceRoot::Local(l));
        // Segments: the labels before a run of statements, then the statements.
        let mut segments: Vec<(Vec<Option<&ast::Expr>>, Vec<&ast::Stmt>)> = Vec::new();
        for it in items {
            match it {
                ast::SwitchItem::Case(e, _) => {
                    if segments.last().is_none_or(|(_, st)| !st.is_empty()) {
                        segments.push((Vec::new(), Vec::new()));
                    }
                    segments.last_mut().expect("pushed").0.push(Some(e));
                }
                ast::SwitchItem::Default(_) => {
                    if segments.last().is_none_or(|(_, st)| !st.is_empty()) {
                        segments.push((Vec::new(), Vec::new()));
                    }
                    segments.last_mut().expect("pushed").0.push(None);
                }
                ast::SwitchItem::Stmt(st) => match segments.last_mut() {
                    Some(seg) => seg.1.push(st),
                    None => {
                        self.error(
                            Diagnostic::error(
                                "E0242",
                                st.span,
                                "statement before the first `case` label",
                            )
                            .with_label("never runs"),
                        );
                    }
                },
            }
        }
        cx.blocks.push(Vec::new());
        cx.emit(ir::Stmt::Store(place(t), v), span);
        let f = cx.push(
            ExprKind::Literal(ir::Literal::Bool(false)),
            Type::BOOL,
            span,
        );
        cx.emit(ir::Stmt::Store(place(hit), f), span);
        // `any`: does some case match?
        let mut any_expr = cx.push(
            ExprKind::Literal(ir::Literal::Bool(false)),
            Type::BOOL,
            span,
        );
        let mut conds: Vec<Vec<ir::ExprId>> = Vec::new();
        for (labels, _) in &segments {
            let mut c = Vec::new();
            for l in labels.iter().flatten() {
                let Some(cv) = self
                    .value(cx, l)
                    .and_then(|cv| self.coerce(cx, cv, &kind, l.span))
                else {
                    continue;
                };
                let lt = cx.push(ExprKind::Load(place(t)), kind.clone(), l.span);
                let eq = cx.push(
                    ExprKind::Binary(ir::BinaryOp::Eq, lt, cv),
                    Type::BOOL,
                    l.span,
                );
                let eq2 = cx.clone_expr(eq);
                any_expr = cx.push(
                    ExprKind::Binary(ir::BinaryOp::LogicalOr, any_expr, eq),
                    Type::BOOL,
                    l.span,
                );
                c.push(eq2);
            }
            conds.push(c);
        }
        cx.emit(ir::Stmt::Store(place(any), any_expr), span);
        cx.breakables.push(true);
        cx.switch_continue.push(None);
        for ((labels, stmts), c) in segments.iter().zip(conds) {
            // enter = !hit && (eq1 || eq2 || … || (has default && !any))
            let mut enter = cx.push(
                ExprKind::Literal(ir::Literal::Bool(false)),
                Type::BOOL,
                span,
            );
            for e in c {
                enter = cx.push(
                    ExprKind::Binary(ir::BinaryOp::LogicalOr, enter, e),
                    Type::BOOL,
                    span,
                );
            }
            if labels.iter().any(|l| l.is_none()) {
                let a = cx.push(ExprKind::Load(place(any)), Type::BOOL, span);
                let na = cx.push(ExprKind::Unary(ir::UnaryOp::Not, a), Type::BOOL, span);
                enter = cx.push(
                    ExprKind::Binary(ir::BinaryOp::LogicalOr, enter, na),
                    Type::BOOL,
                    span,
                );
            }
            let tr = cx.push(ExprKind::Literal(ir::Literal::Bool(true)), Type::BOOL, span);
            cx.emit(
                ir::Stmt::If(enter, vec![(ir::Stmt::Store(place(hit), tr), span)], vec![]),
                span,
            );
            cx.blocks.push(Vec::new());
            cx.scopes.push(Default::default());
            for st in stmts {
                self.stmt(cx, st);
            }
            cx.scopes.pop();
            let body = cx.blocks.pop().unwrap_or_default();
            let h = cx.push(ExprKind::Load(place(hit)), Type::BOOL, span);
            cx.emit(ir::Stmt::If(h, body, vec![]), span);
        }
        cx.breakables.pop();
        let flag = cx.switch_continue.pop().flatten();
        cx.emit(ir::Stmt::Break, span);
        let body = cx.blocks.pop().unwrap_or_default();
        cx.emit(ir::Stmt::Loop(body, vec![]), span);
        if let Some(flag) = flag {
            // A `continue` left the switch: clear the flag and continue the enclosing loop.
            let set = cx.push(ExprKind::Load(place(flag)), Type::BOOL, span);
            cx.blocks.push(Vec::new());
            let f = cx.push(
                ExprKind::Literal(ir::Literal::Bool(false)),
                Type::BOOL,
                span,
            );
            cx.emit(ir::Stmt::Store(place(flag), f), span);
            emit_continue(cx, span);
            let then = cx.blocks.pop().unwrap_or_default();
            cx.emit(ir::Stmt::If(set, then, vec![]), span);
        }
    }

    fn local_decl(&mut self, cx: &mut FnCx, d: &ast::VarDecl) {
        let is_static = d.modifiers.iter().any(|(m, _)| *m == ast::Modifier::Static);
        let is_const = d.modifiers.iter().any(|(m, _)| *m == ast::Modifier::Const);
        let Some(base) = self.resolve_type(&d.ty) else {
            // Declare the names anyway so that their uses do not report again.
            for decl in &d.declarators {
                let l = cx.new_local(&decl.name.name, Type::Void);
                cx.scopes
                    .last_mut()
                    .expect("scope")
                    .insert(decl.name.name.clone(), ScopeVar::Local(l));
            }
            return;
        };
        // A local resource refers to a binding chosen at run time (`Texture2D t = texs[i];`,
        // `RaytracingAccelerationStructure s = GetTLAS(i);`); `static` ones stay at file scope.
        if matches!(base, Type::Resource(_)) && is_static {
            self.error(
                Diagnostic::error(
                    "E0202",
                    d.ty.span,
                    "this resource can only be declared at file scope",
                )
                .with_label("local resource"),
            );
            return;
        }
        if base == Type::Void {
            self.error(
                Diagnostic::error("E0210", d.ty.span, "variables cannot have type `void`")
                    .with_label("void variable"),
            );
            return;
        }
        for decl in &d.declarators {
            self.no_bitfield(decl);
            self.check_access_qualifiers(decl, false);
            // `float3 n[] = { a, b, c };`: the initializer gives the length.
            if matches!(decl.array.first(), Some(None)) && !is_static {
                let Some((ty, scalars)) = self.unsized_array(cx, &base, decl) else {
                    let l = cx.new_local(&decl.name.name, Type::Void);
                    cx.scopes
                        .last_mut()
                        .expect("scope")
                        .insert(decl.name.name.clone(), ScopeVar::Local(l));
                    continue;
                };
                let local = cx.new_local(&decl.name.name, ty.clone());
                let place = ir::Place::root(ir::PlaceRoot::Local(local));
                if let Some(init) = &decl.init {
                    self.initialize_flat(cx, place, &ty, scalars, init);
                }
                cx.scopes
                    .last_mut()
                    .expect("scope")
                    .insert(decl.name.name.clone(), ScopeVar::Local(local));
                continue;
            }
            let Some(ty) = self.array_type(base.clone(), decl) else {
                continue;
            };
            // A `const` integer with a constant initializer can size arrays later on.
            if is_const
                && ty.scalar_kind().is_some_and(|k| k.is_integer())
                && ty.components() == Some(1)
            {
                if let Some(init) = &decl.init {
                    let before = self.diags.len();
                    match self.const_i64(init) {
                        Some(v) => {
                            self.local_consts.insert(decl.name.name.clone(), v);
                        }
                        None => {
                            self.diags.truncate(before);
                            self.local_consts.remove(&decl.name.name);
                        }
                    }
                }
            } else {
                self.local_consts.remove(&decl.name.name);
            }
            if is_static {
                self.static_local(cx, decl, ty, is_const);
                continue;
            }
            if self.hit_object.is_some() && self.holds_hit_object(&ty) {
                self.facts_of(cx.id)
                    .intrinsics
                    .push((dxr_abi::Intrinsic::HitObject, d.ty.span));
            }
            // The initializer is evaluated before the name comes into scope.
            let local = cx.new_local(&decl.name.name, ty.clone());
            let place = ir::Place::root(ir::PlaceRoot::Local(local));
            match &decl.init {
                None if matches!(ty, Type::RayQuery(_)) => {
                    // Declaring a RayQuery creates its state; copies share it.
                    let Type::RayQuery(flags) = ty else {
                        unreachable!()
                    };
                    let f = cx.push(
                        ExprKind::Literal(ir::Literal::Uint(flags)),
                        Type::UINT,
                        decl.span,
                    );
                    cx.emit(
                        ir::Stmt::RayQuery {
                            handle: None,
                            op: None,
                            args: vec![f],
                            accel: None,
                            ray: None,
                            result: Some(local),
                        },
                        decl.span,
                    );
                }
                // A declared hit object (alone, in an array or a struct) is a NOP (SER spec),
                // not uninitialized.
                None if self.hit_object.is_some() && self.holds_hit_object(&ty) => {
                    self.make_nop(cx, place, decl.span)
                }
                None => {
                    self.uninit_decls
                        .push((cx.id.0, local.0, decl.span.file.0, decl.span.start));
                    cx.emit(ir::Stmt::Zero(place), decl.span)
                }
                Some(init) => self.initialize(cx, place, &ty, init),
            }
            cx.scopes
                .last_mut()
                .expect("scope")
                .insert(decl.name.name.clone(), ScopeVar::Local(local));
        }
    }

    /// `static T x = init;` in a function: one copy per invocation (like a `static` global,
    /// zeroed when the entry starts), initialised the first time the declaration runs (C++
    /// semantics), visible in its block only.
    fn static_local(&mut self, cx: &mut FnCx, decl: &ast::Declarator, ty: Type, is_const: bool) {
        if matches!(ty, Type::RayQuery(_)) {
            self.error(
                Diagnostic::error(
                    "E0211",
                    decl.name.span,
                    "`static` RayQuery objects are not supported",
                )
                .with_label("static RayQuery"),
            );
            return;
        }
        let add = |s: &mut Self, name: String, ty: Type| {
            let offset = s
                .module
                .statics_size
                .next_multiple_of(s.module.align_of(&ty));
            s.module.statics_size = offset + s.module.size_of(&ty).max(4);
            let g = ir::GlobalId(s.module.globals.len() as u32);
            s.module.globals.push(ir::Global {
                name,
                kind: ir::GlobalKind::Static { offset, ty },
            });
            g
        };
        let fname = cx.func.name.clone();
        let g = add(self, format!("{fname}::{}", decl.name.name), ty.clone());
        if let Some(init) = &decl.init {
            // if (!guard) { guard = true; x = init; }
            let guard = add(
                self,
                format!("{fname}::{}$init", decl.name.name),
                Type::BOOL,
            );
            let gp = ir::Place::root(ir::PlaceRoot::Global(guard));
            let span = decl.span;
            let done = cx.push(ExprKind::Load(gp.clone()), Type::BOOL, span);
            cx.blocks.push(Vec::new());
            let t = cx.push(ExprKind::Literal(ir::Literal::Bool(true)), Type::BOOL, span);
            cx.emit(ir::Stmt::Store(gp, t), span);
            self.initialize(cx, ir::Place::root(ir::PlaceRoot::Global(g)), &ty, init);
            let body = cx.blocks.pop().unwrap_or_default();
            cx.emit(ir::Stmt::If(done, vec![], body), span);
        } else if is_const {
            self.error(
                Diagnostic::error(
                    "E0208",
                    decl.name.span,
                    format!("`static const {}` needs an initializer", decl.name.name),
                )
                .with_label("no value given"),
            );
        }
        cx.scopes
            .last_mut()
            .expect("scope")
            .insert(decl.name.name.clone(), ScopeVar::Static(g));
    }

    pub(crate) fn initialize(
        &mut self,
        cx: &mut FnCx,
        place: ir::Place,
        ty: &Type,
        init: &ast::Expr,
    ) {
        if let Type::Resource(_) = ty {
            self.store_resource(cx, place, ty, init);
            return;
        }
        if let ast::ExprKind::InitList(items) = &init.kind {
            if self.hit_object.is_some() && self.holds_hit_object(ty) {
                for i in items {
                    let _ = self.expr(cx, i);
                }
                self.error(
                    Diagnostic::error(
                        "E0232",
                        init.span,
                        "a `dx::HitObject` is not made from an initializer list",
                    )
                    .with_label("a hit object comes from a static function")
                    .with_note("use dx::HitObject::TraceRay, MakeMiss, MakeNop or FromRayQuery, or declare one (a NOP)"),
                );
                return;
            }
            if self.has_bitfields(ty) {
                self.error(
                    Diagnostic::error(
                        "E0211",
                        init.span,
                        format!(
                            "initializer lists for `{}`, which has bitfields, are not supported yet",
                            self.type_str(ty)
                        ),
                    )
                    .with_label("initializer list")
                    .with_note("zero it with `(T)0` and assign the fields"),
                );
                return;
            }
            // Initializer lists are flattened to scalars and matched to the leaves in order.
            let mut scalars = Vec::new();
            for item in items {
                self.flatten_init(cx, item, &mut scalars);
            }
            self.initialize_flat(cx, place, ty, scalars, init);
            return;
        }
        if ty.is_value() {
            if let Some(v) = self
                .value(cx, init)
                .and_then(|v| self.coerce(cx, v, ty, init.span))
            {
                cx.emit(ir::Stmt::Store(place, v), init.span);
            }
            return;
        }
        let v = self.expr(cx, init);
        match self.view_as_struct(cx, v, init.span) {
            Val::Place(src, sty) if &sty == ty => cx.emit(ir::Stmt::Copy(place, src), init.span),
            Val::Poison => {}
            _ => {
                self.error(
                    Diagnostic::error(
                        "E0220",
                        init.span,
                        format!("mismatched types: expected `{}`", self.type_str(ty)),
                    )
                    .with_label("use a value of the same type or an initializer list"),
                );
            }
        }
    }

    /// `T name[] = { … }`: the array type whose length the initializer list gives (its
    /// scalars divided by those of one element), with the list's scalars, already lowered.
    #[allow(clippy::type_complexity)]
    pub(crate) fn unsized_array(
        &mut self,
        cx: &mut FnCx,
        base: &Type,
        decl: &ast::Declarator,
    ) -> Option<(Type, Vec<Option<(ir::ExprId, Type, Span)>>)> {
        let Some(ast::ExprKind::InitList(items)) = decl.init.as_ref().map(|i| &i.kind) else {
            self.error(
                Diagnostic::error("E0204", decl.name.span, "array size is required here")
                    .with_label("unsized array without an initializer list"),
            );
            return None;
        };
        let inner = ast::Declarator {
            array: decl.array[1..].to_vec(),
            ..decl.clone()
        };
        let elem = self.array_type(base.clone(), &inner)?;
        let mut scalars = Vec::new();
        for item in items {
            self.flatten_init(cx, item, &mut scalars);
        }
        if scalars.iter().any(|s| s.is_none()) {
            return None;
        }
        let per = scalars_in(&self.module, &elem);
        if per == 0 || scalars.is_empty() || scalars.len() % per != 0 {
            self.error(
                Diagnostic::error(
                    "E0233",
                    decl.init.as_ref().map_or(decl.span, |i| i.span),
                    format!(
                        "{} initializer values do not make whole `{}` elements ({per} values each)",
                        scalars.len(),
                        self.type_str(&elem)
                    ),
                )
                .with_label("wrong number of values"),
            );
            return None;
        }
        let n = (scalars.len() / per) as u32;
        Some((Type::Array(Box::new(elem), n), scalars))
    }

    /// Stores flattened initializer scalars into the leaves of `place`.
    #[allow(clippy::type_complexity)]
    pub(crate) fn initialize_flat(
        &mut self,
        cx: &mut FnCx,
        place: ir::Place,
        ty: &Type,
        scalars: Vec<Option<(ir::ExprId, Type, Span)>>,
        init: &ast::Expr,
    ) {
        {
            // Counted from the type first: the leaves below are one place per element.
            let total = total_scalars(&self.module, ty);
            if scalars.iter().any(|s| s.is_none()) {
                return;
            }
            if total > MAX_INIT_SCALARS {
                self.error(
                    Diagnostic::error(
                        "E0233",
                        init.span,
                        format!(
                            "`{}` has {total} values to initialize; an initializer list may set at most 2^20 (a table that large belongs in a buffer)",
                            self.type_str(ty)
                        ),
                    )
                    .with_label("too many values"),
                );
                return;
            }
            if scalars.len() as u64 != total {
                self.error(
                    Diagnostic::error(
                        "E0233",
                        init.span,
                        format!(
                            "`{}` needs {total} initializer value{}, found {}",
                            self.type_str(ty),
                            if total == 1 { "" } else { "s" },
                            scalars.len()
                        ),
                    )
                    .with_label("wrong number of values"),
                );
                return;
            }
            let leaves = leaves(&self.module, cx, place.clone(), ty);
            let mut it = scalars.into_iter().flatten();
            for (leaf, lty) in leaves {
                let n = scalar_count(&lty);
                let k = lty.scalar_kind().unwrap_or(ir::ScalarKind::Float);
                let mut parts = Vec::new();
                for _ in 0..n {
                    let (v, vt, span) = it.next().expect("counted above");
                    match self.coerce(cx, (v, vt), &Type::Scalar(k), span) {
                        Some(v) => parts.push(v),
                        None => return,
                    }
                }
                let v = if parts.len() == 1 {
                    parts[0]
                } else {
                    cx.push(ExprKind::Compose(parts), lty.clone(), init.span)
                };
                cx.emit(ir::Stmt::Store(leaf, v), init.span);
            }
        }
    }

    /// Appends the scalar components of an initializer item (`None` marks a failed item).
    #[allow(clippy::type_complexity)]
    fn flatten_init(
        &mut self,
        cx: &mut FnCx,
        item: &ast::Expr,
        out: &mut Vec<Option<(ir::ExprId, Type, Span)>>,
    ) {
        if let ast::ExprKind::InitList(items) = &item.kind {
            for i in items {
                self.flatten_init(cx, i, out);
            }
            return;
        }
        let v = self.expr(cx, item);
        let (place, ty) = match v {
            Val::Poison => {
                out.push(None);
                return;
            }
            Val::Place(p, t) => (p, t),
            other => {
                let Some((id, ty)) = self.use_value(cx, other, item.span) else {
                    out.push(None);
                    return;
                };
                if ty.components() == Some(1) {
                    out.push(Some((id, ty, item.span)));
                    return;
                }
                // A vector value is kept in a temporary so that each component can be read.
                let t = cx.temp(ty.clone());
                cx.emit(
                    ir::Stmt::Store(ir::Place::root(ir::PlaceRoot::Local(t)), id),
                    item.span,
                );
                (ir::Place::root(ir::PlaceRoot::Local(t)), ty)
            }
        };
        for (leaf, lty) in leaves(&self.module, cx, place, &ty) {
            let n = scalar_count(&lty);
            let k = lty.scalar_kind().unwrap_or(ir::ScalarKind::Float);
            for c in 0..n {
                let mut p = cx.clone_place(&leaf);
                if let Some((_, cols)) = lty.matrix_dims() {
                    // Matrices flatten row by row.
                    let row = cx.push(
                        ExprKind::Literal(ir::Literal::Uint((c / cols) as u32)),
                        Type::UINT,
                        item.span,
                    );
                    p.path.push(ir::PlaceElem::Index(row));
                    if cols > 1 {
                        p.path.push(ir::PlaceElem::Components(vec![c % cols]));
                    }
                } else if n > 1 {
                    p.path.push(ir::PlaceElem::Components(vec![c]));
                }
                let sty = Type::Scalar(k);
                out.push(Some((
                    cx.push(ExprKind::Load(p), sty.clone(), item.span),
                    sty,
                    item.span,
                )));
            }
        }
    }
}

/// The scalar, vector and matrix leaves of a place, in memory order (array elements get
/// literal indices pushed into `cx`).
pub(crate) fn leaves(
    m: &ir::Module,
    cx: &mut FnCx,
    place: ir::Place,
    ty: &Type,
) -> Vec<(ir::Place, Type)> {
    let mut out = Vec::new();
    fn walk(
        m: &ir::Module,
        cx: &mut FnCx,
        place: ir::Place,
        ty: &Type,
        out: &mut Vec<(ir::Place, Type)>,
    ) {
        match ty {
            Type::Struct(s) => {
                for (i, (_, ft)) in m.struct_def(*s).fields.iter().enumerate() {
                    let mut p = cx.clone_place(&place);
                    p.path.push(ir::PlaceElem::Field(i as u32));
                    walk(m, cx, p, ft, out);
                }
            }
            Type::Array(elem, n) => {
                for i in 0..*n {
                    let mut p = cx.clone_place(&place);
                    let ix = cx.push(
                        ExprKind::Literal(ir::Literal::Uint(i)),
                        Type::UINT,
                        Span::default(),
                    );
                    p.path.push(ir::PlaceElem::Index(ix));
                    walk(m, cx, p, elem, out);
                }
            }
            t if t.is_value() => out.push((place, t.clone())),
            _ => {}
        }
    }
    walk(m, cx, place, ty, &mut out);
    out
}

fn ends_in_return(b: &ir::Block) -> bool {
    match b.last() {
        Some((ir::Stmt::Return(_) | ir::Stmt::ReturnAggregate(_), _)) => true,
        Some((ir::Stmt::If(_, t, e), _)) => ends_in_return(t) && ends_in_return(e),
        // `for (;;) { … return v; }`: a loop nothing breaks out of never reaches its end.
        Some((ir::Stmt::Loop(body, cont), _)) => !breaks(body) && !breaks(cont),
        _ => false,
    }
}

/// Whether every path through these statements ends in a `return` (C's rule, on the syntax
/// tree: `switch` with a `default` and no `break`, loops that never end, `if`/`else`). A
/// statement after one that always returns is unreachable, so a sequence returns when one of
/// its statements does and none before it can leave the sequence by `break` or `continue`.
fn stmts_return(stmts: &[ast::Stmt]) -> bool {
    for s in stmts {
        if stmt_returns(s) {
            return true;
        }
        if leaves_sequence(s) {
            return false;
        }
    }
    false
}

fn stmt_returns(s: &ast::Stmt) -> bool {
    use ast::StmtKind as S;
    match &s.kind {
        S::Return(_) | S::Discard => true,
        S::Block(b) => stmts_return(&b.stmts),
        S::If(_, t, Some(e)) => stmt_returns(t) && stmt_returns(e),
        // A loop whose condition is always true ends only by `break` (or `return`).
        S::While(c, body) => always_true(Some(c)) && !leaves_loop(body),
        S::For(_, c, _, body) => always_true(c.as_ref()) && !leaves_loop(body),
        S::DoWhile(body, c) => {
            (stmt_returns(body) && !leaves_sequence(body))
                || (always_true(Some(c)) && !leaves_loop(body))
        }
        S::Switch(_, items) => {
            // With fallthrough every case runs on to the end: the statements after the last
            // label must return, nothing may break out, and an unmatched value needs `default`.
            let has_default = items
                .iter()
                .any(|i| matches!(i, ast::SwitchItem::Default(_)));
            let last_label = items
                .iter()
                .rposition(|i| !matches!(i, ast::SwitchItem::Stmt(_)))
                .map_or(0, |i| i + 1);
            let body: Vec<ast::Stmt> = items
                .iter()
                .filter_map(|i| match i {
                    ast::SwitchItem::Stmt(s) => Some(s.clone()),
                    _ => None,
                })
                .collect();
            let tail: Vec<ast::Stmt> = items[last_label..]
                .iter()
                .filter_map(|i| match i {
                    ast::SwitchItem::Stmt(s) => Some(s.clone()),
                    _ => None,
                })
                .collect();
            has_default && !body.iter().any(breaks_out) && stmts_return(&tail)
        }
        _ => false,
    }
}

fn always_true(c: Option<&ast::Expr>) -> bool {
    match c {
        None => true,
        Some(e) => match &e.kind {
            ast::ExprKind::Bool(b) => *b,
            ast::ExprKind::Int(i) => i.value != 0,
            _ => false,
        },
    }
}

/// Whether a statement can leave the sequence it stands in by `break` or `continue` (of an
/// enclosing loop or switch).
fn leaves_sequence(s: &ast::Stmt) -> bool {
    use ast::StmtKind as S;
    match &s.kind {
        S::Break | S::Continue => true,
        S::Block(b) => b.stmts.iter().any(leaves_sequence),
        S::If(_, t, e) => leaves_sequence(t) || e.as_ref().is_some_and(|e| leaves_sequence(e)),
        // Nested loops take their own breaks and continues; a switch takes breaks only.
        S::Switch(_, items) => items.iter().any(|i| match i {
            ast::SwitchItem::Stmt(s) => continues_out(s),
            _ => false,
        }),
        _ => false,
    }
}

/// Whether a loop body can end the loop by `break`.
fn leaves_loop(body: &ast::Stmt) -> bool {
    breaks_out(body)
}

/// Whether a statement breaks out of the innermost loop or switch around it.
fn breaks_out(s: &ast::Stmt) -> bool {
    use ast::StmtKind as S;
    match &s.kind {
        S::Break => true,
        S::Block(b) => b.stmts.iter().any(breaks_out),
        S::If(_, t, e) => breaks_out(t) || e.as_ref().is_some_and(|e| breaks_out(e)),
        _ => false,
    }
}

/// Whether a statement inside a switch continues an enclosing loop.
fn continues_out(s: &ast::Stmt) -> bool {
    use ast::StmtKind as S;
    match &s.kind {
        S::Continue => true,
        S::Block(b) => b.stmts.iter().any(continues_out),
        S::If(_, t, e) => continues_out(t) || e.as_ref().is_some_and(|e| continues_out(e)),
        S::Switch(_, items) => items.iter().any(|i| match i {
            ast::SwitchItem::Stmt(s) => continues_out(s),
            _ => false,
        }),
        _ => false,
    }
}

/// Whether a block breaks out of the loop it belongs to (breaks of nested loops and switches,
/// which are loops too, do not count).
fn breaks(b: &ir::Block) -> bool {
    b.iter().any(|(s, _)| match s {
        ir::Stmt::Break => true,
        ir::Stmt::If(_, t, e) => breaks(t) || breaks(e),
        _ => false,
    })
}

fn has_error_stmt(stmts: &[ast::Stmt]) -> bool {
    use ast::StmtKind as S;
    stmts.iter().any(|s| match &s.kind {
        S::Error => true,
        S::Block(b) => has_error_stmt(&b.stmts),
        S::If(_, t, e) => {
            has_error_stmt(std::slice::from_ref(t))
                || e.as_ref()
                    .is_some_and(|e| has_error_stmt(std::slice::from_ref(e)))
        }
        S::While(_, b) | S::DoWhile(b, _) | S::For(_, _, _, b) => {
            has_error_stmt(std::slice::from_ref(b))
        }
        _ => false,
    })
}

/// Scalars in any type (struct fields and array elements counted).
fn scalars_in(m: &ir::Module, t: &Type) -> usize {
    match t {
        Type::Struct(s) => m
            .struct_def(*s)
            .fields
            .iter()
            .map(|(_, f)| scalars_in(m, f))
            .sum(),
        Type::Array(e, n) => scalars_in(m, e) * *n as usize,
        t => scalar_count(t) as usize,
    }
}

/// Scalars in a scalar, vector or matrix.
/// The most scalars an initializer list may set (each becomes IR).
const MAX_INIT_SCALARS: u64 = 1 << 20;

/// The scalars in a value of type `t` (arrays and structs included), saturating.
fn total_scalars(m: &ir::Module, t: &Type) -> u64 {
    match t {
        Type::Struct(s) => m
            .struct_def(*s)
            .fields
            .iter()
            .fold(0u64, |a, (_, ft)| a.saturating_add(total_scalars(m, ft))),
        Type::Array(elem, n) => total_scalars(m, elem).saturating_mul(*n as u64),
        t => scalar_count(t) as u64,
    }
}

fn scalar_count(t: &Type) -> u8 {
    match t {
        Type::Matrix(_, r, c) => r * c,
        t => t.components().unwrap_or(1),
    }
}

/// `continue`: in a loop a jump to its continuing block; inside a `switch` (lowered as a loop of
/// its own) it sets the switch's flag and breaks out, and the code after the switch continues
/// the enclosing loop.
fn emit_continue(cx: &mut FnCx, span: Span) {
    if cx.breakables.last() != Some(&true) {
        cx.emit(ir::Stmt::Continue, span);
        return;
    }
    let flag = match cx.switch_continue.last().copied().flatten() {
        Some(f) => f,
        None => {
            let f = cx.temp(Type::BOOL);
            if let Some(last) = cx.switch_continue.last_mut() {
                *last = Some(f);
            }
            f
        }
    };
    let t = cx.push(ExprKind::Literal(ir::Literal::Bool(true)), Type::BOOL, span);
    cx.emit(
        ir::Stmt::Store(ir::Place::root(ir::PlaceRoot::Local(flag)), t),
        span,
    );
    cx.emit(ir::Stmt::Break, span);
}

/// Whether an initializer's statements compute constants only: literals, arithmetic, math and
/// reads of temporaries, of `target` and of globals already in the constant block.
/// Writes the values of an initializer's statements into the constant image at `base`, if
/// every statement stores a constant (see [`dxr_interp::eval_const`]) into a leaf reached by
/// constant steps; returns whether it did (then the statements are not needed).
fn fold_into_image(
    m: &mut ir::Module,
    f: &ir::Function,
    ty: &Type,
    base: u32,
    stmts: &[(ir::Stmt, Span)],
) -> bool {
    let mut writes: Vec<(usize, ir::ScalarKind, u64)> = Vec::new();
    for (s, _) in stmts {
        let ir::Stmt::Store(p, e) = s else {
            return false;
        };
        let Some(lanes) = dxr_interp::eval_const(f, *e) else {
            return false;
        };
        let mut t = ty.clone();
        let mut off = 0u32;
        let mut comps: Option<&[u8]> = None;
        for step in &p.path {
            match (step, &t) {
                (ir::PlaceElem::Field(i), Type::Struct(sid)) => {
                    off += m.field_offset(*sid, *i);
                    t = m.struct_def(*sid).fields[*i as usize].1.clone();
                }
                (ir::PlaceElem::Base(b), _) => t = Type::Struct(*b),
                (ir::PlaceElem::Index(ix), _) => {
                    let Some(&[i]) = dxr_interp::eval_const(f, *ix).as_deref() else {
                        return false;
                    };
                    let (elem, n) = match &t {
                        Type::Array(e, n) => ((**e).clone(), *n),
                        Type::Matrix(k, r, c) => (Type::vec(*k, *c), *r as u32),
                        _ => return false,
                    };
                    if i >= n as u64 {
                        return false;
                    }
                    off += i as u32 * m.size_of(&elem);
                    t = elem;
                }
                (ir::PlaceElem::Components(c), Type::Vector(k, _)) => {
                    comps = Some(c);
                    t = Type::vec(*k, c.len() as u8);
                }
                _ => return false,
            }
        }
        let Some(k) = t.scalar_kind() else {
            return false;
        };
        for (j, l) in lanes.iter().enumerate() {
            let at = comps.map_or(j as u32, |c| c.get(j).copied().unwrap_or(0) as u32);
            writes.push(((base + off + at * k.size()) as usize, k, *l));
        }
    }
    let end = m.constants_size as usize;
    if m.constant_image.len() < end {
        m.constant_image.resize(end, 0);
    }
    for (at, k, bits) in writes {
        let bytes = bits.to_le_bytes();
        let n = k.size() as usize;
        m.constant_image[at..at + n].copy_from_slice(&bytes[..n]);
    }
    true
}

fn constant_stmts(
    m: &ir::Module,
    f: &ir::Function,
    target: ir::GlobalId,
    stmts: &[(ir::Stmt, Span)],
) -> bool {
    let place = |p: &ir::Place| -> bool {
        let root = match p.root {
            ir::PlaceRoot::Local(_) => true,
            ir::PlaceRoot::Param(_) => false,
            ir::PlaceRoot::Global(g) => {
                g == target || matches!(m.global(g).kind, ir::GlobalKind::Constant { .. })
            }
        };
        root && p.path.iter().all(|e| match e {
            ir::PlaceElem::Field(_) | ir::PlaceElem::Components(_) | ir::PlaceElem::Base(_) => true,
            ir::PlaceElem::Index(i) | ir::PlaceElem::Lane(i) => constant_expr(m, f, target, *i),
            ir::PlaceElem::Texel(_) | ir::PlaceElem::Byte(_) => false,
        })
    };
    stmts.iter().all(|(s, _)| match s {
        ir::Stmt::Store(p, e) => place(p) && constant_expr(m, f, target, *e),
        ir::Stmt::Copy(a, b) => place(a) && place(b),
        ir::Stmt::Zero(p) => place(p),
        ir::Stmt::If(c, a, b) => {
            constant_expr(m, f, target, *c)
                && constant_stmts(m, f, target, a)
                && constant_stmts(m, f, target, b)
        }
        ir::Stmt::Loop(a, b) => constant_stmts(m, f, target, a) && constant_stmts(m, f, target, b),
        ir::Stmt::Break | ir::Stmt::Continue => true,
        _ => false,
    })
}

fn constant_expr(m: &ir::Module, f: &ir::Function, target: ir::GlobalId, e: ir::ExprId) -> bool {
    use ir::ExprKind as K;
    let all = |v: &[ir::ExprId]| v.iter().all(|e| constant_expr(m, f, target, *e));
    match &f.expr(e).kind {
        K::Literal(_) => true,
        K::Load(p) => constant_stmts(
            m,
            f,
            target,
            &[(ir::Stmt::Zero(p.clone()), Span::default())],
        ),
        K::Compose(v) | K::Math(_, v) => all(v),
        K::Splat(a) | K::Swizzle(a, _) | K::Unary(_, a) | K::Convert(a) | K::MatrixResize(a) => {
            constant_expr(m, f, target, *a)
        }
        K::Binary(_, a, b) => all(&[*a, *b]),
        K::Select(a, b, c) => all(&[*a, *b, *c]),
        _ => false,
    }
}

impl Sema<'_> {
    /// Whether a struct in `ty` has bitfields (their storage words are not leaves of their own).
    fn has_bitfields(&self, ty: &Type) -> bool {
        match ty {
            Type::Struct(sid) => {
                self.bitfields.keys().any(|(s, _)| *s == sid.0)
                    || self
                        .module
                        .struct_def(*sid)
                        .fields
                        .iter()
                        .any(|(_, f)| self.has_bitfields(f))
            }
            Type::Array(e, _) => self.has_bitfields(e),
            _ => false,
        }
    }
}
