//! Whole-module checks: entry signatures, recursion, and the per-stage intrinsic table applied
//! over each entry point's call graph.

use crate::Sema;
use dxr_abi::{ComputeInput, Intrinsic, Stage};
use dxr_diag::{Diagnostic, Span};
use dxr_ir::{self as ir, ScalarKind, Type};
use dxr_syntax::ast;
use std::collections::HashSet;

/// The largest attribute struct DXR allows (D3D12_RAYTRACING_MAX_ATTRIBUTE_SIZE_IN_BYTES).
pub const MAX_ATTRIBUTE_BYTES: u32 = 32;

impl Sema<'_> {
    /// Whether `ty` is a user struct made only of numeric fields (payload, attribute and callable
    /// parameter types must be).
    fn numeric_struct(&self, ty: &Type) -> bool {
        fn numeric(m: &ir::Module, t: &Type) -> bool {
            match t {
                Type::Scalar(_) | Type::Vector(..) => true,
                Type::Array(t, _) => numeric(m, t),
                Type::Struct(s) => m.struct_def(*s).fields.iter().all(|(_, t)| numeric(m, t)),
                _ => false,
            }
        }
        matches!(ty, Type::Struct(_)) && numeric(&self.module, ty)
    }
}

pub(crate) fn check_entry_signature(
    s: &mut Sema,
    id: ir::FuncId,
    f: &ast::FunctionDecl,
    stage: Stage,
) {
    let sig = s.signatures[id.0 as usize].clone();
    if sig.ret != Type::Void {
        s.error(
            Diagnostic::error(
                "E0301",
                f.ret.span,
                format!("a {stage} shader must return `void`"),
            )
            .with_label(format!("returns `{}`", s.type_str(&sig.ret))),
        );
    }
    let want: &[&str] = match stage {
        Stage::RayGeneration | Stage::Intersection | Stage::Compute => &[],
        Stage::AnyHit | Stage::ClosestHit => &["payload", "attributes"],
        Stage::Miss => &["payload"],
        Stage::Callable => &["parameter"],
    };
    if f.params.len() != want.len() {
        let expected = match stage {
            Stage::RayGeneration | Stage::Intersection | Stage::Compute => {
                "no parameters".to_string()
            }
            Stage::AnyHit | Stage::ClosestHit => {
                "`(inout Payload payload, in Attributes attr)`".to_string()
            }
            Stage::Miss => "`(inout Payload payload)`".to_string(),
            Stage::Callable => "`(inout Param param)`".to_string(),
        };
        s.error(
            Diagnostic::error(
                "E0302",
                f.name.span,
                format!("incorrect number of entry parameters: a {stage} shader takes {expected}"),
            )
            .with_label(format!(
                "has {} parameter{}",
                f.params.len(),
                if f.params.len() == 1 { "" } else { "s" }
            )),
        );
        return;
    }
    for (i, role) in want.iter().enumerate() {
        let p = &f.params[i];
        let ty = sig.params[i].ty.clone();
        if s.forbid_hit_object(&ty, &format!("the {role} of a {stage} shader"), p.ty.span) {
            continue;
        }
        if !s.numeric_struct(&ty) {
            s.error(
                Diagnostic::error(
                    "E0303",
                    p.ty.span,
                    format!("the {role} of a {stage} shader must be a user-defined struct of numeric fields"),
                )
                .with_label(format!("found `{}`", s.type_str(&ty))),
            );
            continue;
        }
        if *role == "attributes" {
            if p.dir != ast::ParamDir::In {
                s.error(
                    Diagnostic::error("E0305", p.span, "the attribute parameter must be `in`")
                        .with_label("remove `out`/`inout`"),
                );
            }
            let size = s.module.size_of(&ty);
            if size > MAX_ATTRIBUTE_BYTES {
                s.error(
                    Diagnostic::error(
                        "E0306",
                        p.ty.span,
                        format!("attribute structs may hold at most {MAX_ATTRIBUTE_BYTES} bytes; `{}` has {size}", s.type_str(&ty)),
                    )
                    .with_label("too large"),
                );
            }
        } else if p.dir != ast::ParamDir::InOut {
            s.error(
                Diagnostic::error(
                    "E0304",
                    p.span,
                    format!("the {role} parameter of a {stage} shader must be `inout`"),
                )
                .with_label("declare it `inout`"),
            );
        }
    }
}

/// A compute entry returns `void` and each parameter is an `in` integer scalar or vector that
/// carries one of the compute system values. Returns the inputs in parameter order.
pub(crate) fn check_compute_signature(
    s: &mut Sema,
    id: ir::FuncId,
    f: &ast::FunctionDecl,
) -> Option<Vec<ComputeInput>> {
    let sig = s.signatures[id.0 as usize].clone();
    let mut ok = true;
    if sig.ret != Type::Void {
        ok = false;
        s.error(
            Diagnostic::error("E0301", f.ret.span, "a compute shader must return `void`")
                .with_label(format!("returns `{}`", s.type_str(&sig.ret))),
        );
    }
    let known: Vec<&str> = ComputeInput::ALL.iter().map(|c| c.semantic()).collect();
    let mut inputs = Vec::new();
    for (i, p) in f.params.iter().enumerate() {
        let Some(input) = p
            .semantic
            .as_ref()
            .and_then(|sem| ComputeInput::from_semantic(&sem.name))
        else {
            ok = false;
            let span = p.semantic.as_ref().map_or(p.span, |s| s.span);
            s.error(
                Diagnostic::error(
                    "E0309",
                    span,
                    format!(
                        "compute shader parameter `{}` needs a compute system-value semantic",
                        p.name.name
                    ),
                )
                .with_label(match &p.semantic {
                    Some(sem) => format!("`{}` is not a compute input", sem.name),
                    None => "no semantic".to_string(),
                })
                .with_note(format!("the compute inputs are: {}", known.join(", "))),
            );
            continue;
        };
        let ty = &sig.params[i].ty;
        let n = match ty {
            Type::Scalar(ScalarKind::Uint | ScalarKind::Int) => Some(1),
            Type::Vector(ScalarKind::Uint | ScalarKind::Int, n) => Some(*n as u32),
            _ => None,
        };
        if n.is_none_or(|n| n > input.components()) || p.dir != ast::ParamDir::In {
            ok = false;
            let want = if input.components() == 1 {
                "`uint`"
            } else {
                "`uint`, `uint2` or `uint3`"
            };
            s.error(
                Diagnostic::error(
                    "E0309",
                    p.span,
                    format!("`{}` is {want} (an `in` parameter)", input.semantic()),
                )
                .with_label(format!("declared `{}`", s.type_str(ty))),
            );
            continue;
        }
        inputs.push(input);
    }
    ok.then_some(inputs)
}

/// Hit-group subobjects name shaders of the library in the right stages (DXR rejects the state
/// object otherwise).
fn check_hit_group_subobjects(s: &mut Sema) {
    let subobjects = s.module.subobjects.clone();
    for so in &subobjects {
        let stages: &[Stage] = match so.kind.as_str() {
            "TriangleHitGroup" => &[Stage::AnyHit, Stage::ClosestHit],
            "ProceduralPrimitiveHitGroup" => {
                &[Stage::AnyHit, Stage::ClosestHit, Stage::Intersection]
            }
            _ => continue,
        };
        for (arg, stage) in so.args.iter().zip(stages) {
            let dxr_abi::SubobjectArg::Str(name) = arg else {
                continue;
            };
            if name.is_empty() {
                continue;
            }
            let found = s.module.entries.iter().find(|e| &e.name == name);
            if found.is_none_or(|e| e.stage != *stage) {
                let span = s.subobject_spans.get(&so.name).copied().unwrap_or_default();
                s.error(
                    Diagnostic::error(
                        "E0247",
                        span,
                        format!(
                            "hit group `{}` names `{name}` as its {stage} shader, but the library has no {stage} shader of that name",
                            so.name
                        ),
                    )
                    .with_label("in this hit group"),
                );
            }
        }
    }
}

pub(crate) fn check_module(s: &mut Sema) {
    check_recursion(s);
    check_private_memory(s);
    check_hit_group_subobjects(s);
    unread_payload_fields(s);
    unwritten_payload_fields(s);
    let entries = s.module.entries.clone();
    for e in entries.iter().filter(|e| e.stage == Stage::Intersection) {
        report_hit_types(s, e);
    }
    for e in &entries {
        let mut reported = HashSet::new();
        let mut path = vec![(e.func, None::<Span>)];
        walk_stage(s, e, &mut path, &mut reported);
    }
    // After the stage checks: on code with errors the warning would be noise.
    unread_trace_payloads(s);
    crate::uninit::uninitialized_uses(s);
}

fn walk_stage(
    s: &mut Sema,
    entry: &ir::EntryPoint,
    path: &mut Vec<(ir::FuncId, Option<Span>)>,
    reported: &mut HashSet<(Intrinsic, Span)>,
) {
    let (func, _) = *path.last().expect("non-empty path");
    let facts = s.facts[func.0 as usize].clone();
    for (intrinsic, span) in facts.intrinsics {
        let info = intrinsic.info();
        if info.stages.contains(entry.stage) || !reported.insert((intrinsic, span)) {
            continue;
        }
        let mut chain: Vec<String> = path
            .iter()
            .map(|(f, _)| s.module.function(*f).name.clone())
            .collect();
        chain.push(info.name.to_string());
        let allowed: Vec<&str> = info.stages.stages().map(|st| st.attribute_name()).collect();
        let mut d = Diagnostic::error(
            "E0400",
            span,
            format!(
                "`{}` is not available in {}: {}",
                info.name,
                entry.stage,
                chain.join(" → ")
            ),
        )
        .with_label(format!("not available in {}", entry.stage))
        .with_note(format!(
            "`{}` is available in: {}",
            info.name,
            allowed.join(", ")
        ));
        for (f, call) in path.iter().skip(1) {
            if let Some(c) = call {
                d = d.with_secondary(*c, format!("`{}` called here", s.module.function(*f).name));
            }
        }
        if let Some(fs) = s.signatures.get(entry.func.0 as usize) {
            d = d.with_secondary(fs.span, format!("{} entry point", entry.stage));
        }
        if info.name == "HitKind" && entry.stage == Stage::Intersection {
            d = d.with_note(
                "DXC accepts HitKind() in intersection shaders, but its value there is undefined",
            );
        }
        s.error(d);
    }
    for (callee, span) in facts.calls {
        if path.iter().any(|(f, _)| *f == callee) {
            continue; // recursion, reported separately
        }
        path.push((callee, Some(span)));
        walk_stage(s, entry, path, reported);
        path.pop();
    }
}

/// E0404: every `ReportHit` an intersection shader reaches passes one attribute struct (the hit
/// group's shaders take exactly one).
fn report_hit_types(s: &mut Sema, entry: &ir::EntryPoint) {
    let mut seen = HashSet::new();
    let mut stack = vec![entry.func];
    let mut first: Option<(ir::StructId, Span)> = None;
    while let Some(f) = stack.pop() {
        if !seen.insert(f.0) {
            continue;
        }
        let facts = s.facts[f.0 as usize].clone();
        stack.extend(facts.calls.iter().map(|(c, _)| *c).rev());
        for (ty, span) in facts.report_hits {
            match first {
                None => first = Some((ty, span)),
                Some((t0, s0)) if t0 != ty => {
                    let (a, b) = (
                        s.module.struct_def(t0).name.clone(),
                        s.module.struct_def(ty).name.clone(),
                    );
                    s.error(
                        Diagnostic::error(
                            "E0404",
                            span,
                            format!(
                                "intersection shader `{}` reports `{b}` here but `{a}` elsewhere: every ReportHit of one intersection shader passes the same attribute struct",
                                s.module.function(entry.func).name
                            ),
                        )
                        .with_label(format!("`{b}`"))
                        .with_secondary(s0, format!("`{a}` reported here")),
                    );
                }
                _ => {}
            }
        }
    }
}

/// [policy] The private memory (locals, parameters and `static` globals) one entry point may
/// need along its deepest call chain. Shaders run on native stacks: 32 nested TraceRay levels
/// of this size fit the 64 MiB worker stacks, and a compute thread's 1 MiB coroutine stack
/// keeps half for host calls. GPUs spill far smaller arrays to scratch memory.
pub(crate) const MAX_PRIVATE_BYTES: u64 = 512 * 1024;

fn check_private_memory(s: &mut Sema) {
    // Per function: the bytes along its deepest chain and the callee that chain goes through.
    fn need(s: &Sema, f: usize, memo: &mut [Option<(u64, Option<usize>)>]) -> u64 {
        if let Some((n, _)) = memo[f] {
            return n;
        }
        // Recursion is reported elsewhere; a cycle counts once.
        memo[f] = Some((0, None));
        let func = &s.module.functions[f];
        let own: u64 = func
            .locals
            .iter()
            .map(|l| s.module.size_of(&l.ty) as u64)
            .chain(func.params.iter().map(|p| s.module.size_of(&p.ty) as u64))
            .sum();
        let mut deepest = (0, None);
        for (callee, _) in &s.facts[f].calls {
            let c = callee.0 as usize;
            let n = need(s, c, memo);
            if n > deepest.0 {
                deepest = (n, Some(c));
            }
        }
        let total = own + deepest.0;
        memo[f] = Some((total, deepest.1));
        total
    }
    let mut memo = vec![None; s.module.functions.len()];
    let entries = s.module.entries.clone();
    for e in &entries {
        let total = need(s, e.func.0 as usize, &mut memo) + s.module.statics_size as u64;
        if total <= MAX_PRIVATE_BYTES {
            continue;
        }
        let mut chain = vec![s.module.function(e.func).name.clone()];
        let mut at = memo[e.func.0 as usize].and_then(|(_, c)| c);
        while let Some(c) = at.filter(|_| chain.len() < 64) {
            chain.push(s.module.functions[c].name.clone());
            at = memo[c].and_then(|(_, c)| c);
        }
        let span = s
            .signatures
            .get(e.func.0 as usize)
            .map(|sig| sig.span)
            .unwrap_or_default();
        s.error(
            Diagnostic::error(
                "E0251",
                span,
                format!(
                    "{} shader `{}` needs {total} bytes of private memory along {}; at most {MAX_PRIVATE_BYTES} are supported",
                    e.stage,
                    e.name,
                    chain.join(" → ")
                ),
            )
            .with_label("too much private memory")
            .with_note("locals, parameters and `static` globals live on the native stack; keep large tables in buffers (or `groupshared` memory in compute shaders)"),
        );
    }
}

fn check_recursion(s: &mut Sema) {
    let n = s.module.functions.len();
    // 0 = unvisited, 1 = on the stack, 2 = done.
    let mut state = vec![0u8; n];
    let mut stack = Vec::new();
    // In source order of the definitions (a prototype's function is defined where its body is),
    // so the cycle reported does not depend on which was declared first.
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&f| {
        let sp = s.module.functions[f].span;
        (sp.file, sp.start)
    });
    for f in order {
        if state[f] == 0 {
            dfs(s, f, &mut state, &mut stack);
        }
    }
}

fn dfs(s: &mut Sema, f: usize, state: &mut [u8], stack: &mut Vec<usize>) {
    state[f] = 1;
    stack.push(f);
    for (callee, span) in s.facts[f].calls.clone() {
        let c = callee.0 as usize;
        if state[c] == 1 {
            let start = stack.iter().position(|x| *x == c).unwrap_or(0);
            let mut chain: Vec<String> = stack[start..]
                .iter()
                .map(|x| s.module.functions[*x].name.clone())
                .collect();
            chain.push(s.module.functions[c].name.clone());
            s.error(
                Diagnostic::error(
                    "E0307",
                    span,
                    format!("recursion is not allowed in HLSL: {}", chain.join(" → ")),
                )
                .with_label("recursive call"),
            );
        } else if state[c] == 0 {
            dfs(s, c, state, stack);
        }
    }
    stack.pop();
    state[f] = 2;
}

/// Marks the fields a place reads: the struct fields its path passes through, and every field of
/// a struct it reads whole.
fn mark_place(m: &ir::Module, f: &ir::Function, p: &ir::Place, read: &mut HashSet<(u32, u32)>) {
    let mut ty = match p.root {
        ir::PlaceRoot::Local(l) => f.locals[l.0 as usize].ty.clone(),
        ir::PlaceRoot::Param(i) => f.params[i as usize].ty.clone(),
        ir::PlaceRoot::Global(_) => return,
    };
    for e in &p.path {
        match (e, &ty) {
            (ir::PlaceElem::Field(i), Type::Struct(sid)) => {
                read.insert((sid.0, *i));
                ty = m.struct_def(*sid).fields[*i as usize].1.clone();
            }
            (ir::PlaceElem::Index(_), Type::Array(el, _)) => ty = (**el).clone(),
            (ir::PlaceElem::Base(b), _) => ty = Type::Struct(*b),
            _ => return,
        }
    }
    mark_whole(m, &ty, read);
}

fn mark_whole(m: &ir::Module, ty: &Type, read: &mut HashSet<(u32, u32)>) {
    match ty {
        Type::Struct(sid) => {
            for (i, (_, ft)) in m.struct_def(*sid).fields.iter().enumerate() {
                read.insert((sid.0, i as u32));
                mark_whole(m, ft, read);
            }
        }
        Type::Array(el, _) => mark_whole(m, el, read),
        _ => {}
    }
}

fn mark_block(m: &ir::Module, f: &ir::Function, b: &ir::Block, read: &mut HashSet<(u32, u32)>) {
    for (st, _) in b {
        match st {
            ir::Stmt::Copy(_, src) | ir::Stmt::ReturnAggregate(src) => mark_place(m, f, src, read),
            ir::Stmt::Call(_, args, _) => {
                for a in args {
                    if let ir::Arg::Aggregate(p) | ir::Arg::Ref(p) = a {
                        mark_place(m, f, p, read);
                    }
                }
            }
            ir::Stmt::If(_, t, e) => {
                mark_block(m, f, t, read);
                mark_block(m, f, e, read);
            }
            ir::Stmt::Loop(b, c) => {
                mark_block(m, f, b, read);
                mark_block(m, f, c, read);
            }
            ir::Stmt::CallShader { param, .. } => mark_place(m, f, param, read),
            _ => {}
        }
    }
}

/// W0003: payload fields no shader ever reads (a larger payload costs every ray).
fn unread_payload_fields(s: &mut Sema) {
    // On code with errors the IR is incomplete and the warning would be noise.
    if s.diags.iter().any(|d| d.is_error()) {
        return;
    }
    let m = &s.module;
    let mut payloads: Vec<ir::StructId> = Vec::new();
    for e in &m.entries {
        if matches!(e.stage, Stage::AnyHit | Stage::ClosestHit | Stage::Miss) {
            if let Some(Type::Struct(sid)) = m.function(e.func).params.first().map(|p| &p.ty) {
                if !payloads.contains(sid) {
                    payloads.push(*sid);
                }
            }
        }
    }
    if payloads.is_empty() {
        return;
    }
    let mut read = HashSet::new();
    for f in &m.functions {
        for e in &f.exprs {
            if let ir::ExprKind::Load(p) = &e.kind {
                mark_place(m, f, p, &mut read);
            }
        }
        mark_block(m, f, &f.body, &mut read);
    }
    let mut warnings = Vec::new();
    for sid in payloads {
        let def = m.struct_def(sid);
        for (i, (name, _)) in def.fields.iter().enumerate() {
            if read.contains(&(sid.0, i as u32)) {
                continue;
            }
            if let Some(span) = s.field_spans.get(&sid.0).and_then(|v| v.get(i)) {
                warnings.push(
                    Diagnostic::warning(
                        "W0003",
                        *span,
                        format!("payload field `{}.{name}` is never read", def.name),
                    )
                    .with_label("written or carried, but no shader reads it")
                    .with_note("every ray carries the whole payload: remove unused fields to keep it small"),
                );
            }
        }
    }
    s.diags.extend(warnings);
}

/// W0008: a payload field something reads but nothing writes — not the ray generation shader
/// before its TraceRay, not a hit or miss shader, not a helper through `inout`: it reads as 0
/// here and is undefined on a GPU. A declaration without initializer (`Payload p;`) writes
/// nothing; `(Payload)0`, an initializer list or a copy writes every field.
fn unwritten_payload_fields(s: &mut Sema) {
    if s.diags.iter().any(|d| d.is_error()) {
        return;
    }
    let m = &s.module;
    let mut payloads: Vec<ir::StructId> = Vec::new();
    for e in &m.entries {
        if matches!(e.stage, Stage::AnyHit | Stage::ClosestHit | Stage::Miss) {
            if let Some(Type::Struct(sid)) = m.function(e.func).params.first().map(|p| &p.ty) {
                if !payloads.contains(sid) {
                    payloads.push(*sid);
                }
            }
        }
    }
    // Only payloads this module also traces with: a library of hit shaders alone does not
    // see its callers, which may write every field.
    let mut traced = HashSet::new();
    for f in &m.functions {
        collect_trace_types(&f.body, &mut traced);
    }
    payloads.retain(|p| traced.contains(&p.0));
    if payloads.is_empty() {
        return;
    }
    let decls: HashSet<(u32, u32, u32, u32)> = s.uninit_decls.iter().copied().collect();
    let (mut read, mut written) = (HashSet::new(), HashSet::new());
    fn writes(
        m: &ir::Module,
        fi: u32,
        f: &ir::Function,
        b: &ir::Block,
        decls: &HashSet<(u32, u32, u32, u32)>,
        out: &mut HashSet<(u32, u32)>,
    ) {
        for (st, span) in b {
            match st {
                ir::Stmt::Store(p, _) | ir::Stmt::Copy(p, _) => mark_place(m, f, p, out),
                ir::Stmt::Zero(p) => {
                    let decl = match p.root {
                        ir::PlaceRoot::Local(l) if p.path.is_empty() => {
                            decls.contains(&(fi, l.0, span.file.0, span.start))
                        }
                        _ => false,
                    };
                    if !decl {
                        mark_place(m, f, p, out);
                    }
                }
                ir::Stmt::Call(_, args, result) => {
                    for a in args {
                        if let ir::Arg::Ref(p) = a {
                            mark_place(m, f, p, out);
                        }
                    }
                    if let Some(l) = result {
                        mark_place(m, f, &ir::Place::root(ir::PlaceRoot::Local(*l)), out);
                    }
                }
                ir::Stmt::CallShader { param, .. } => mark_place(m, f, param, out),
                ir::Stmt::If(_, a, b) | ir::Stmt::Loop(a, b) => {
                    writes(m, fi, f, a, decls, out);
                    writes(m, fi, f, b, decls, out);
                }
                _ => {}
            }
        }
    }
    for (fi, f) in m.functions.iter().enumerate() {
        for e in &f.exprs {
            if let ir::ExprKind::Load(p) = &e.kind {
                mark_place(m, f, p, &mut read);
            }
        }
        mark_block(m, f, &f.body, &mut read);
        writes(m, fi as u32, f, &f.body, &decls, &mut written);
    }
    let mut warnings = Vec::new();
    for sid in payloads {
        let def = m.struct_def(sid);
        for (i, (name, _)) in def.fields.iter().enumerate() {
            let key = (sid.0, i as u32);
            if !read.contains(&key) || written.contains(&key) {
                continue;
            }
            if let Some(span) = s.field_spans.get(&sid.0).and_then(|v| v.get(i)) {
                warnings.push(
                    Diagnostic::warning(
                        "W0008",
                        *span,
                        format!(
                            "payload field `{}.{name}` is read but never written",
                            def.name
                        ),
                    )
                    .with_label("no shader and no caller writes it")
                    .with_note("here it reads as zero; on a GPU its value is undefined"),
                );
            }
        }
    }
    s.diags.extend(warnings);
}

/// W0004: a `TraceRay` into a local payload that the function never reads (the shaders' results
/// are thrown away; usually a forgotten use or the wrong variable).
fn unread_trace_payloads(s: &mut Sema) {
    if s.diags.iter().any(|d| d.is_error()) {
        return;
    }
    let mut warnings = Vec::new();
    for f in &s.module.functions {
        let mut traces = Vec::new();
        collect_traces(&f.body, &mut traces);
        if traces.is_empty() {
            continue;
        }
        let mut read = HashSet::new();
        let mut note = |p: &ir::Place| {
            if let ir::PlaceRoot::Local(l) = p.root {
                read.insert(l.0);
            }
        };
        for e in &f.exprs {
            if let ir::ExprKind::Load(p) = &e.kind {
                note(p);
            }
        }
        reads_in_block(&f.body, &mut note);
        for (local, span) in traces {
            if !read.contains(&local) {
                let name = &f.locals[local as usize].name;
                warnings.push(
                    Diagnostic::warning(
                        "W0004",
                        span,
                        format!("the payload `{name}` of this TraceRay is never read"),
                    )
                    .with_label("the shaders' results are discarded")
                    .with_note("read the payload after the call, or pass the variable you meant"),
                );
            }
        }
    }
    s.diags.extend(warnings);
}

fn collect_trace_types(b: &ir::Block, out: &mut HashSet<u32>) {
    for (st, _) in b {
        match st {
            ir::Stmt::TraceRay(t) => {
                out.insert(t.payload_type.0);
            }
            ir::Stmt::If(_, a, b) | ir::Stmt::Loop(a, b) => {
                collect_trace_types(a, out);
                collect_trace_types(b, out);
            }
            _ => {}
        }
    }
}

fn collect_traces(b: &ir::Block, out: &mut Vec<(u32, Span)>) {
    for (st, span) in b {
        match st {
            ir::Stmt::TraceRay(t) => {
                if let ir::PlaceRoot::Local(l) = t.payload.root {
                    out.push((l.0, *span));
                }
            }
            ir::Stmt::If(_, a, b) | ir::Stmt::Loop(a, b) => {
                collect_traces(a, out);
                collect_traces(b, out);
            }
            _ => {}
        }
    }
}

/// Places statements read from (besides expression loads).
fn reads_in_block(b: &ir::Block, note: &mut dyn FnMut(&ir::Place)) {
    for (st, _) in b {
        match st {
            ir::Stmt::Copy(_, src) | ir::Stmt::ReturnAggregate(src) => note(src),
            ir::Stmt::Call(_, args, _) => {
                for a in args {
                    if let ir::Arg::Aggregate(p) | ir::Arg::Ref(p) = a {
                        note(p);
                    }
                }
            }
            ir::Stmt::CallShader { param, .. } => note(param),
            ir::Stmt::ReportHit { attributes, .. } => note(attributes),
            ir::Stmt::If(_, a, b) | ir::Stmt::Loop(a, b) => {
                reads_in_block(a, note);
                reads_in_block(b, note);
            }
            _ => {}
        }
    }
}

/// A function declared by a prototype and never defined may stay unused (DXC links only what
/// the entries reach); called from an entry's call graph it is an error (E0253).
pub(crate) fn undefined_prototypes(s: &mut Sema) {
    if s.prototypes.is_empty() {
        return;
    }
    let mut reached = vec![false; s.module.functions.len()];
    let mut todo: Vec<ir::FuncId> = s.module.entries.iter().map(|e| e.func).collect();
    let mut calls: Vec<(ir::FuncId, ir::FuncId, Span)> = Vec::new();
    while let Some(f) = todo.pop() {
        if std::mem::replace(&mut reached[f.0 as usize], true) {
            continue;
        }
        for (callee, span) in &s.facts[f.0 as usize].calls {
            calls.push((f, *callee, *span));
            todo.push(*callee);
        }
    }
    let mut undefined: Vec<(ir::FuncId, Span)> = calls
        .iter()
        .filter(|(_, callee, _)| s.prototypes.contains(callee))
        .map(|(_, callee, span)| (*callee, *span))
        .collect();
    undefined.sort_by_key(|(_, span)| (span.file, span.start));
    undefined.dedup_by_key(|(f, _)| *f);
    for (f, span) in undefined {
        let name = s.module.function(f).name.clone();
        let decl = s.module.function(f).span;
        s.error(
            Diagnostic::error(
                "E0253",
                span,
                format!("`{name}` is declared but never defined"),
            )
            .with_label("called here")
            .with_secondary(decl, "declared here"),
        );
    }
}
