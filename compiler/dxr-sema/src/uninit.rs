//! W0007: a local declared without an initializer, or an `out` parameter, read before it is
//! written (DXC's `-Wuninitialized` and `-Wsometimes-uninitialized`). Here such a variable
//! reads as zero; on a GPU it is undefined, so the read is almost always a bug.
//!
//! A forward data-flow over each function's structured IR, tracking scalar, vector and matrix
//! variables (as clang does; structs and arrays are not tracked). Any write counts as
//! initialising, a partial one (`v.x = 1`) too; passing a variable as an `out` or `inout`
//! argument writes it (as clang treats references), and `TraceRay` and `CallShader` write
//! their payload (it is commonly filled by the shaders). Each variable is reported once, at its first
//! uninitialised read: "is used uninitialized" when every path reaches it so, "may be" when
//! some do.

use crate::Sema;
use dxr_diag::{Diagnostic, Span};
use dxr_ir::{self as ir, ExprKind, PlaceElem, PlaceRoot};
use std::collections::{HashMap, HashSet};

/// Which tracked variables are uninitialised: on some path (`maybe`) and on every path (`must`).
#[derive(Clone, PartialEq)]
struct State {
    maybe: Vec<bool>,
    must: Vec<bool>,
}

impl State {
    fn join(a: Option<State>, b: Option<State>) -> Option<State> {
        match (a, b) {
            (None, x) | (x, None) => x,
            (Some(a), Some(b)) => Some(State {
                maybe: a
                    .maybe
                    .iter()
                    .zip(&b.maybe)
                    .map(|(x, y)| *x || *y)
                    .collect(),
                must: a.must.iter().zip(&b.must).map(|(x, y)| *x && *y).collect(),
            }),
        }
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum Var {
    Local(u32),
    Param(u32),
}

struct Walk<'a> {
    f: &'a ir::Function,
    /// Tracked variables, by index into the state vectors.
    index: HashMap<Var, usize>,
    /// Declarations without an initializer: (local, span of its zeroing statement).
    decls: &'a HashSet<(u32, u32, u32)>,
    reported: HashSet<usize>,
    /// Per enclosing loop: the states at its `break`s and at its `continue`s.
    loops: Vec<(Option<State>, Option<State>)>,
    warnings: Vec<Diagnostic>,
}

fn tracked(t: &ir::Type) -> bool {
    matches!(
        t,
        ir::Type::Scalar(_) | ir::Type::Vector(..) | ir::Type::Matrix(..)
    )
}

/// Runs the check over every function that declares an uninitialised tracked local or has
/// an `out` parameter.
pub(crate) fn uninitialized_uses(s: &mut Sema) {
    if s.diags.iter().any(|d| d.is_error()) {
        return;
    }
    let mut warnings = Vec::new();
    for (fi, f) in s.module.functions.iter().enumerate() {
        let decls: HashSet<(u32, u32, u32)> = s
            .uninit_decls
            .iter()
            .filter(|(func, ..)| *func == fi as u32)
            .map(|(_, l, file, start)| (*l, *file, *start))
            .collect();
        let mut index = HashMap::new();
        for (l, _, _) in &decls {
            if tracked(&f.locals[*l as usize].ty) {
                let n = index.len();
                index.entry(Var::Local(*l)).or_insert(n);
            }
        }
        let mut entry_uninit = Vec::new();
        for (i, p) in f.params.iter().enumerate() {
            if p.kind == ir::ParamKind::Out && tracked(&p.ty) {
                let n = index.len();
                index.insert(Var::Param(i as u32), n);
                entry_uninit.push(n);
            }
        }
        if index.is_empty() {
            continue;
        }
        let n = index.len();
        let mut st = State {
            maybe: vec![false; n],
            must: vec![false; n],
        };
        for i in entry_uninit {
            st.maybe[i] = true;
            st.must[i] = true;
        }
        let mut w = Walk {
            f,
            index,
            decls: &decls,
            reported: HashSet::new(),
            loops: Vec::new(),
            warnings: Vec::new(),
        };
        w.block(&f.body, Some(st));
        warnings.extend(w.warnings);
    }
    s.diags.extend(warnings);
}

impl Walk<'_> {
    fn var(&self, root: PlaceRoot) -> Option<usize> {
        match root {
            PlaceRoot::Local(l) => self.index.get(&Var::Local(l.0)).copied(),
            PlaceRoot::Param(p) => self.index.get(&Var::Param(p)).copied(),
            PlaceRoot::Global(_) => None,
        }
    }

    fn name(&self, root: PlaceRoot) -> (String, bool) {
        match root {
            PlaceRoot::Local(l) => (self.f.locals[l.0 as usize].name.clone(), false),
            PlaceRoot::Param(p) => (self.f.params[p as usize].name.clone(), true),
            PlaceRoot::Global(_) => (String::new(), false),
        }
    }

    /// A read of the place's variable (and of its index expressions).
    fn read(&mut self, p: &ir::Place, span: Span, st: &mut Option<State>) {
        self.place_indices(p, st);
        let (Some(i), Some(s)) = (self.var(p.root), st.as_mut()) else {
            return;
        };
        if !s.maybe[i] {
            return;
        }
        let must = s.must[i];
        s.maybe[i] = false;
        s.must[i] = false;
        if !self.reported.insert(i) {
            return;
        }
        let (name, param) = self.name(p.root);
        let what = if param { "out parameter" } else { "variable" };
        let (msg, label) = if must {
            (
                format!("{what} `{name}` is used uninitialized"),
                "read before anything is written to it",
            )
        } else {
            (
                format!("{what} `{name}` may be used uninitialized"),
                "on some paths nothing is written to it before this read",
            )
        };
        let d = Diagnostic::warning("W0007", span, msg)
            .with_label(label)
            .with_note("here it reads as zero; on a GPU its value is undefined");
        self.warnings.push(d);
    }

    /// A write of the place's variable (its index expressions are read).
    fn write(&mut self, p: &ir::Place, st: &mut Option<State>) {
        self.place_indices(p, st);
        if let (Some(i), Some(s)) = (self.var(p.root), st.as_mut()) {
            s.maybe[i] = false;
            s.must[i] = false;
        }
    }

    fn place_indices(&mut self, p: &ir::Place, st: &mut Option<State>) {
        for e in &p.path {
            if let PlaceElem::Index(x)
            | PlaceElem::Texel(x)
            | PlaceElem::Lane(x)
            | PlaceElem::Byte(x) = e
            {
                self.expr(*x, st);
            }
        }
    }

    fn expr(&mut self, id: ir::ExprId, st: &mut Option<State>) {
        let e = self.f.expr(id);
        let span = e.span;
        match &e.kind {
            ExprKind::Load(p) => self.read(p, span, st),
            ExprKind::Compose(v) | ExprKind::Math(_, v) => {
                for x in v {
                    self.expr(*x, st);
                }
            }
            ExprKind::Splat(x)
            | ExprKind::Swizzle(x, _)
            | ExprKind::Unary(_, x)
            | ExprKind::Convert(x)
            | ExprKind::TextureLoad(_, x)
            | ExprKind::MatrixResize(x)
            | ExprKind::RawLoad(_, x) => self.expr(*x, st),
            ExprKind::Binary(_, a, b) => {
                self.expr(*a, st);
                self.expr(*b, st);
            }
            ExprKind::Select(c, a, b) => {
                self.expr(*c, st);
                self.expr(*a, st);
                self.expr(*b, st);
            }
            ExprKind::Gather { uv, compare, .. } => {
                self.expr(*uv, st);
                if let Some(c) = compare {
                    self.expr(*c, st);
                }
            }
            ExprKind::SampleCmp { uv, compare, .. } => {
                self.expr(*uv, st);
                self.expr(*compare, st);
            }
            ExprKind::Sample { uv, lod, .. } => {
                self.expr(*uv, st);
                self.expr(*lod, st);
            }
            ExprKind::Literal(_)
            | ExprKind::SystemValue(_)
            | ExprKind::ResourceInfo(..)
            | ExprKind::ResourceSlot(_) => {}
        }
    }

    /// The tracked variables a block writes anywhere (syntactically).
    fn writes(&self, b: &ir::Block, out: &mut HashSet<usize>) {
        use ir::Stmt as S;
        let mut put = |p: &ir::Place| {
            if let Some(i) = self.var(p.root) {
                out.insert(i);
            }
        };
        let mut nested = Vec::new();
        for (s, _) in b {
            match s {
                S::Store(p, _) | S::Copy(p, _) | S::Zero(p) => put(p),
                S::Call(_, args, result) => {
                    for a in args {
                        if let ir::Arg::Ref(p) = a {
                            put(p);
                        }
                    }
                    if let Some(l) = result {
                        put(&ir::Place::root(PlaceRoot::Local(*l)));
                    }
                }
                S::TraceRay(t) => put(&t.payload),
                S::CallShader { param, .. } => put(param),
                S::HitObject(h) => {
                    for p in h.hit.iter().chain(h.data.iter().map(|(p, _)| p)) {
                        put(p);
                    }
                    if let Some(l) = h.result {
                        put(&ir::Place::root(PlaceRoot::Local(l)));
                    }
                }
                S::Atomic(_, _, _, Some(o)) | S::AtomicCompareExchange(_, _, _, Some(o)) => put(o),
                S::CounterAdd { old: l, .. }
                | S::ReportHit { result: l, .. }
                | S::Wave { result: l, .. }
                | S::RayQuery {
                    result: Some(l), ..
                } => put(&ir::Place::root(PlaceRoot::Local(*l))),
                S::If(_, a, b) | S::Loop(a, b) => nested.push((a, b)),
                _ => {}
            }
        }
        for (a, b) in nested {
            self.writes(a, out);
            self.writes(b, out);
        }
    }

    fn local(&mut self, l: ir::LocalId, st: &mut Option<State>) {
        self.write(&ir::Place::root(PlaceRoot::Local(l)), st);
    }

    /// Runs a block from `st`; returns the state after it (`None`: unreachable).
    fn block(&mut self, b: &ir::Block, mut st: Option<State>) -> Option<State> {
        for (s, span) in b {
            st = self.stmt(s, *span, st);
        }
        st
    }

    fn stmt(&mut self, s: &ir::Stmt, span: Span, mut st: Option<State>) -> Option<State> {
        use ir::Stmt as S;
        st.as_ref()?;
        match s {
            S::Store(p, v) => {
                self.expr(*v, &mut st);
                self.write(p, &mut st);
            }
            S::Copy(d, src) => {
                self.read(src, span, &mut st);
                self.write(d, &mut st);
            }
            S::Zero(p) => {
                let decl = match p.root {
                    PlaceRoot::Local(l) if p.path.is_empty() => {
                        self.decls.contains(&(l.0, span.file.0, span.start))
                    }
                    _ => false,
                };
                match (decl, self.var(p.root), st.as_mut()) {
                    (true, Some(i), Some(s)) => {
                        // The declaration: from here the variable is uninitialised.
                        s.maybe[i] = true;
                        s.must[i] = true;
                    }
                    _ => self.write(p, &mut st),
                }
            }
            S::If(c, a, b) => {
                self.expr(*c, &mut st);
                let x = self.block(a, st.clone());
                let y = self.block(b, st);
                return State::join(x, y);
            }
            S::Loop(body, cont) => {
                // At the head, a variable declared outside the loop may be uninitialised only
                // if it may be at the entry (writes in the loop only initialise), and is on
                // every path only if nothing in the loop writes it (the back edge may bring it
                // written); those declared inside are marked again at their declaration.
                let mut written = HashSet::new();
                self.writes(body, &mut written);
                self.writes(cont, &mut written);
                if let Some(s) = st.as_mut() {
                    for i in &written {
                        s.must[*i] = false;
                    }
                }
                self.loops.push((None, None));
                let after_body = self.block(body, st);
                let continues = self.loops.last_mut().and_then(|l| l.1.take());
                // The continuing block's end goes back to the head; only breaks leave.
                self.block(cont, State::join(after_body, continues));
                let (mut breaks, _) = self.loops.pop().unwrap_or((None, None));
                // After the loop, what it writes anywhere counts as written: shader loops run
                // over known ranges (`for (i = 0; i < 4; i++) m[i] = …`), and a `switch` (a
                // loop here) whose cases all write has paths the analysis cannot rule out.
                if let Some(s) = breaks.as_mut() {
                    for i in written {
                        s.maybe[i] = false;
                        s.must[i] = false;
                    }
                }
                return breaks;
            }
            S::Break => {
                if let Some(l) = self.loops.last_mut() {
                    l.0 = State::join(l.0.take(), st);
                }
                return None;
            }
            S::Continue => {
                if let Some(l) = self.loops.last_mut() {
                    l.1 = State::join(l.1.take(), st);
                }
                return None;
            }
            S::Return(v) => {
                if let Some(v) = v {
                    self.expr(*v, &mut st);
                }
                return None;
            }
            S::ReturnAggregate(p) => {
                self.read(p, span, &mut st);
                return None;
            }
            S::IgnoreHit | S::AcceptHitAndEndSearch => return None,
            S::BindResource { index, .. } => self.expr(*index, &mut st),
            S::Call(_, args, result) => {
                let mut refs = Vec::new();
                for a in args {
                    match a {
                        ir::Arg::Value(e) => self.expr(*e, &mut st),
                        ir::Arg::Aggregate(p) => self.read(p, span, &mut st),
                        // An `inout` argument counts as written, not read (as clang treats
                        // a reference): helpers that fill `inout` results are common.
                        ir::Arg::Ref(place) => {
                            self.place_indices(place, &mut st);
                            refs.push(place);
                        }
                    }
                }
                for p in refs {
                    self.write(p, &mut st);
                }
                if let Some(l) = result {
                    self.local(*l, &mut st);
                }
            }
            S::TraceRay(t) => {
                for e in [t.flags, t.mask, t.contribution, t.multiplier, t.miss] {
                    self.expr(e, &mut st);
                }
                self.read(&t.ray, span, &mut st);
                self.write(&t.payload, &mut st);
            }
            S::CallShader { index, param, .. } => {
                self.expr(*index, &mut st);
                self.write(param, &mut st);
            }
            S::HitObject(h) => {
                use dxr_abi::HitObjectOp as O;
                for e in &h.args {
                    self.expr(*e, &mut st);
                }
                if let Some(r) = &h.ray {
                    self.read(r, span, &mut st);
                }
                let makes = matches!(h.op, O::TraceRay | O::FromRayQuery | O::MakeMiss);
                if let Some(p) = &h.hit {
                    if makes {
                        self.write(p, &mut st);
                    } else {
                        self.read(p, span, &mut st);
                    }
                }
                if let Some((p, _)) = &h.data {
                    if h.op == O::FromRayQuery {
                        self.read(p, span, &mut st);
                    } else {
                        // A payload is inout (written, as TraceRay's); attributes are out.
                        self.write(p, &mut st);
                    }
                }
                if let Some(l) = h.result {
                    self.local(l, &mut st);
                }
            }
            S::TextureStore(_, c, v) | S::RawStore(_, c, v) => {
                self.expr(*c, &mut st);
                self.expr(*v, &mut st);
            }
            S::Atomic(_, p, v, old) => {
                self.expr(*v, &mut st);
                self.place_indices(p, &mut st);
                if let Some(o) = old {
                    self.write(o, &mut st);
                }
            }
            S::AtomicCompareExchange(p, c, v, old) => {
                self.expr(*c, &mut st);
                self.expr(*v, &mut st);
                self.place_indices(p, &mut st);
                if let Some(o) = old {
                    self.write(o, &mut st);
                }
            }
            S::Barrier { .. } => {}
            S::Printf { args, .. } => {
                for a in args {
                    self.expr(*a, &mut st);
                }
            }
            S::CounterAdd { old, .. } => self.local(*old, &mut st),
            S::ReportHit {
                t,
                kind,
                attributes,
                result,
                ..
            } => {
                self.expr(*t, &mut st);
                self.expr(*kind, &mut st);
                self.read(attributes, span, &mut st);
                self.local(*result, &mut st);
            }
            S::RayQuery {
                handle,
                args,
                ray,
                result,
                ..
            } => {
                if let Some(h) = handle {
                    self.expr(*h, &mut st);
                }
                for a in args {
                    self.expr(*a, &mut st);
                }
                if let Some(r) = ray {
                    self.read(r, span, &mut st);
                }
                if let Some(l) = result {
                    self.local(*l, &mut st);
                }
            }
            S::Wave {
                value,
                extra,
                result,
                ..
            } => {
                for e in value.iter().chain(extra) {
                    self.expr(*e, &mut st);
                }
                self.local(*result, &mut st);
            }
        }
        st
    }
}
