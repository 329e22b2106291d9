//! The IR's text form, used by snapshot tests and `dxr-run ir`.
//!
//! Expressions print as `op.type(operands)`; places as `root.field[index].xyz`. The output is
//! deterministic: it depends only on the module.

use crate::*;
use std::fmt::Write;

const COMPONENTS: [char; 4] = ['x', 'y', 'z', 'w'];

/// Prints a whole module.
pub fn print_module(m: &Module) -> String {
    let mut out = String::new();
    for s in &m.structs {
        let fields: Vec<String> = s
            .fields
            .iter()
            .map(|(n, t)| format!("{n}: {}", m.type_name(t)))
            .collect();
        let _ = writeln!(out, "struct {} {{ {} }}", s.name, fields.join(", "));
    }
    for (i, g) in m.globals.iter().enumerate() {
        match &g.kind {
            GlobalKind::Resource { slot, ty } => {
                let _ = writeln!(
                    out,
                    "global g{i} {}: {} slot {slot}",
                    g.name,
                    m.type_name(&Type::Resource(ty.clone()))
                );
            }
            GlobalKind::CBufferField {
                slot, offset, ty, ..
            } => {
                let _ = writeln!(
                    out,
                    "global g{i} {}: {} cbuffer slot {slot} offset {offset}",
                    g.name,
                    m.type_name(ty)
                );
            }
            GlobalKind::Static { .. }
            | GlobalKind::Constant { .. }
            | GlobalKind::GroupShared { .. } => {}
        }
    }
    for (i, g) in m.globals.iter().enumerate() {
        let (what, offset, ty) = match &g.kind {
            GlobalKind::Static { offset, ty } => ("static", offset, ty),
            GlobalKind::Constant { offset, ty } => ("constant", offset, ty),
            GlobalKind::GroupShared { offset, ty } => ("groupshared", offset, ty),
            _ => continue,
        };
        let _ = writeln!(
            out,
            "global g{i} {}: {} {what} offset {offset}",
            g.name,
            m.type_name(ty)
        );
    }
    if let Some(f) = m.static_init {
        let _ = writeln!(out, "static_init fn{}", f.0);
    }
    if let Some(f) = m.const_init {
        let _ = writeln!(out, "const_init fn{}", f.0);
    }
    if !m.constant_image.is_empty() {
        // The values sema computed, as 32-bit words (the first 16).
        let words: Vec<String> = m
            .constant_image
            .chunks(4)
            .take(16)
            .map(|c| {
                let mut w = [0u8; 4];
                w[..c.len()].copy_from_slice(c);
                format!("{:08x}", u32::from_le_bytes(w))
            })
            .collect();
        let more = if m.constant_image.len() > 64 {
            " …"
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "constant_image {} bytes: {}{more}",
            m.constant_image.len(),
            words.join(" ")
        );
    }
    for c in &m.cbuffers {
        let _ = writeln!(out, "cbuffer {} slot {} size {}", c.name, c.slot, c.size);
    }
    for e in &m.entries {
        let _ = write!(out, "entry {} {} = fn{}", e.stage, e.name, e.func.0);
        if e.stage == dxr_abi::Stage::Compute {
            let [x, y, z] = e.numthreads;
            let inputs: Vec<&str> = e.compute_inputs.iter().map(|c| c.semantic()).collect();
            let _ = write!(
                out,
                " numthreads({x}, {y}, {z}) inputs({})",
                inputs.join(", ")
            );
            if let Some((lo, hi)) = e.wave_size {
                let _ = write!(out, " wave_size({lo}, {hi})");
            }
        }
        out.push('\n');
    }
    for (i, f) in m.functions.iter().enumerate() {
        out.push('\n');
        print_function(m, i, f, &mut out);
    }
    out
}

fn print_function(m: &Module, index: usize, f: &Function, out: &mut String) {
    let params: Vec<String> = f
        .params
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let kind = match p.kind {
                ParamKind::In => "",
                ParamKind::Out => "out ",
                ParamKind::InOut => "inout ",
            };
            format!("{kind}p{i} {}: {}", p.name, m.type_name(&p.ty))
        })
        .collect();
    let _ = writeln!(
        out,
        "fn fn{index} {}({}) -> {} {{",
        f.name,
        params.join(", "),
        m.type_name(&f.ret)
    );
    for (i, l) in f.locals.iter().enumerate() {
        let _ = writeln!(out, "    local l{i} {}: {}", l.name, m.type_name(&l.ty));
    }
    let p = Printer { m, f };
    p.block(&f.body, 1, out);
    out.push_str("}\n");
}

struct Printer<'a> {
    m: &'a Module,
    f: &'a Function,
}

impl Printer<'_> {
    fn block(&self, b: &Block, depth: usize, out: &mut String) {
        for (s, _) in b {
            self.stmt(s, depth, out);
        }
    }

    fn stmt(&self, s: &Stmt, depth: usize, out: &mut String) {
        let ind = "    ".repeat(depth);
        match s {
            Stmt::Store(p, v) => {
                let _ = writeln!(out, "{ind}store {} = {}", self.place(p), self.expr(*v));
            }
            Stmt::Copy(d, s) => {
                let _ = writeln!(out, "{ind}copy {} = {}", self.place(d), self.place(s));
            }
            Stmt::Zero(p) => {
                let _ = writeln!(out, "{ind}zero {}", self.place(p));
            }
            Stmt::If(c, t, e) => {
                let _ = writeln!(out, "{ind}if {} {{", self.expr(*c));
                self.block(t, depth + 1, out);
                if !e.is_empty() {
                    let _ = writeln!(out, "{ind}}} else {{");
                    self.block(e, depth + 1, out);
                }
                let _ = writeln!(out, "{ind}}}");
            }
            Stmt::Loop(b, c) => {
                let _ = writeln!(out, "{ind}loop {{");
                self.block(b, depth + 1, out);
                if !c.is_empty() {
                    let _ = writeln!(out, "{ind}}} continuing {{");
                    self.block(c, depth + 1, out);
                }
                let _ = writeln!(out, "{ind}}}");
            }
            Stmt::Break => {
                let _ = writeln!(out, "{ind}break");
            }
            Stmt::Continue => {
                let _ = writeln!(out, "{ind}continue");
            }
            Stmt::BindResource {
                alias,
                first,
                count,
                index,
            } => {
                let _ = writeln!(
                    out,
                    "{ind}bind alias{} = slots[{first} + {}] of {count}",
                    alias & !dxr_abi::RESOURCE_ALIAS_BIT,
                    self.expr(*index)
                );
            }
            Stmt::ReturnAggregate(p) => {
                let _ = writeln!(out, "{ind}return copy {}", self.place(p));
            }
            Stmt::Return(v) => match v {
                Some(v) => {
                    let _ = writeln!(out, "{ind}return {}", self.expr(*v));
                }
                None => {
                    let _ = writeln!(out, "{ind}return");
                }
            },
            Stmt::Call(func, args, result) => {
                let args: Vec<String> = args
                    .iter()
                    .map(|a| match a {
                        Arg::Value(e) => self.expr(*e),
                        Arg::Aggregate(p) => self.place(p),
                        Arg::Ref(p) => format!("&{}", self.place(p)),
                    })
                    .collect();
                let res = result.map(|l| format!("l{} = ", l.0)).unwrap_or_default();
                let _ = writeln!(
                    out,
                    "{ind}{res}call fn{} {}({})",
                    func.0,
                    self.m.function(*func).name,
                    args.join(", ")
                );
            }
            Stmt::TraceRay(t) => {
                let _ = writeln!(
                    out,
                    "{ind}trace_ray g{} flags={} mask={} contribution={} multiplier={} miss={} ray={} payload={}: {}",
                    t.accel.0,
                    self.expr(t.flags),
                    self.expr(t.mask),
                    self.expr(t.contribution),
                    self.expr(t.multiplier),
                    self.expr(t.miss),
                    self.place(&t.ray),
                    self.place(&t.payload),
                    self.m.struct_def(t.payload_type).name
                );
            }
            Stmt::RawStore(g, a, v) => {
                let _ = writeln!(
                    out,
                    "{ind}raw_store {}[{}] = {}",
                    self.m.global(*g).name,
                    self.expr(*a),
                    self.expr(*v)
                );
            }
            Stmt::Atomic(op, p, v, old) => {
                let old = old
                    .as_ref()
                    .map(|o| format!(" -> {}", self.place(o)))
                    .unwrap_or_default();
                let _ = writeln!(
                    out,
                    "{ind}atomic_{} {} {}{old}",
                    op.name().to_lowercase(),
                    self.place(p),
                    self.expr(*v)
                );
            }
            Stmt::AtomicCompareExchange(p, c, v, old) => {
                let old = old
                    .as_ref()
                    .map(|o| format!(" -> {}", self.place(o)))
                    .unwrap_or_default();
                let _ = writeln!(
                    out,
                    "{ind}atomic_compare_exchange {} {} {}{old}",
                    self.place(p),
                    self.expr(*c),
                    self.expr(*v)
                );
            }
            Stmt::CounterAdd { buffer, delta, old } => {
                let _ = writeln!(
                    out,
                    "{ind}l{} = counter_add {} {delta:+}",
                    old.0,
                    self.m.global(*buffer).name
                );
            }
            Stmt::Printf { format, args } => {
                let args: Vec<String> = args.iter().map(|a| self.expr(*a)).collect();
                let f = self
                    .m
                    .strings
                    .get(*format as usize)
                    .map_or("", |s| s.as_str());
                let _ = writeln!(
                    out,
                    "{ind}printf {f:?}{}{}",
                    if args.is_empty() { "" } else { " " },
                    args.join(" ")
                );
            }
            Stmt::Barrier { sync, device } => {
                let _ = writeln!(
                    out,
                    "{ind}barrier{}{}",
                    if *device { " device" } else { "" },
                    if *sync { " group_sync" } else { "" }
                );
            }
            Stmt::IgnoreHit => {
                let _ = writeln!(out, "{ind}ignore_hit");
            }
            Stmt::AcceptHitAndEndSearch => {
                let _ = writeln!(out, "{ind}accept_hit_and_end_search");
            }
            Stmt::ReportHit {
                t,
                kind,
                attributes,
                result,
                ..
            } => {
                let _ = writeln!(
                    out,
                    "{ind}l{} = report_hit t={} kind={} attributes={}",
                    result.0,
                    self.expr(*t),
                    self.expr(*kind),
                    self.place(attributes)
                );
            }
            Stmt::RayQuery {
                handle,
                op,
                args,
                accel,
                ray,
                result,
            } => {
                let name = op.map_or("New", |o| o.name());
                let res = result.map(|l| format!("l{} = ", l.0)).unwrap_or_default();
                let h = handle.map(|h| self.expr(h)).unwrap_or_else(|| "new".into());
                let mut parts: Vec<String> = args.iter().map(|a| self.expr(*a)).collect();
                if let Some(g) = accel {
                    parts.insert(0, self.m.global(*g).name.clone());
                }
                if let Some(r) = ray {
                    parts.push(self.place(r));
                }
                let _ = writeln!(out, "{ind}{res}ray_query.{name} {h}({})", parts.join(", "));
            }
            Stmt::Wave {
                op,
                value,
                extra,
                result,
            } => {
                let parts: Vec<String> = value.iter().chain(extra).map(|e| self.expr(*e)).collect();
                let _ = writeln!(
                    out,
                    "{ind}l{} = wave.{}({})",
                    result.0,
                    op.name(),
                    parts.join(", ")
                );
            }
            Stmt::CallShader { index, param, .. } => {
                let _ = writeln!(
                    out,
                    "{ind}call_shader {} param={}",
                    self.expr(*index),
                    self.place(param)
                );
            }
            Stmt::HitObject(h) => {
                let mut parts: Vec<String> = Vec::new();
                if let Some(p) = &h.hit {
                    parts.push(format!("hit={}", self.place(p)));
                }
                if let Some(g) = h.accel {
                    parts.push(self.m.global(g).name.clone());
                }
                parts.extend(h.args.iter().map(|e| self.expr(*e)));
                if let Some(r) = &h.ray {
                    parts.push(format!("ray={}", self.place(r)));
                }
                if let Some((p, _)) = &h.data {
                    parts.push(format!("data={}", self.place(p)));
                }
                let result = h.result.map_or(String::new(), |l| format!("l{} = ", l.0));
                let _ = writeln!(
                    out,
                    "{ind}{result}hit_object.{:?}({})",
                    h.op,
                    parts.join(", ")
                );
            }
            Stmt::TextureStore(g, c, v) => {
                let _ = writeln!(
                    out,
                    "{ind}texture_store {}[{}] = {}",
                    self.m.global(*g).name,
                    self.expr(*c),
                    self.expr(*v)
                );
            }
        }
    }

    fn place(&self, p: &Place) -> String {
        let (mut s, mut ty) = match p.root {
            PlaceRoot::Local(l) => (format!("l{}", l.0), self.f.locals[l.0 as usize].ty.clone()),
            PlaceRoot::Param(i) => (format!("p{i}"), self.f.params[i as usize].ty.clone()),
            PlaceRoot::Global(g) => {
                let gl = self.m.global(g);
                let ty = match &gl.kind {
                    GlobalKind::CBufferField { ty, .. }
                    | GlobalKind::Static { ty, .. }
                    | GlobalKind::Constant { ty, .. }
                    | GlobalKind::GroupShared { ty, .. } => ty.clone(),
                    GlobalKind::Resource { ty, .. } => Type::Resource(ty.clone()),
                };
                (gl.name.clone(), ty)
            }
        };
        for e in &p.path {
            match e {
                PlaceElem::Field(i) => {
                    if let Type::Struct(sid) = ty {
                        let (name, fty) = &self.m.struct_def(sid).fields[*i as usize];
                        let _ = write!(s, ".{name}");
                        ty = fty.clone();
                    } else {
                        let _ = write!(s, ".f{i}");
                    }
                }
                PlaceElem::Byte(i) => {
                    let _ = write!(s, "[byte {}]", self.expr(*i));
                    ty = Type::UINT;
                }
                PlaceElem::Lane(i) => {
                    let _ = write!(s, "[lane {}]", self.expr(*i));
                    if let Type::Vector(k, _) = ty {
                        ty = Type::Scalar(k);
                    }
                }
                PlaceElem::Base(b) => {
                    let _ = write!(s, ".({})", self.m.struct_def(*b).name);
                    ty = Type::Struct(*b);
                }
                PlaceElem::Index(i) => {
                    let _ = write!(s, "[{}]", self.expr(*i));
                    if let Type::Array(t, _) = ty {
                        ty = *t;
                    }
                }
                PlaceElem::Components(c) => {
                    s.push('.');
                    s.extend(c.iter().map(|c| COMPONENTS[*c as usize]));
                }
                PlaceElem::Texel(c) => {
                    let _ = write!(s, "[texel {}]", self.expr(*c));
                    if let Type::Resource(ResourceType::RwTexture2D(k, n)) = ty {
                        ty = Type::vec(k, n);
                    }
                }
            }
        }
        s
    }

    fn expr(&self, id: ExprId) -> String {
        let e = self.f.expr(id);
        let ty = self.m.type_name(&e.ty);
        match &e.kind {
            ExprKind::Literal(l) => match l {
                Literal::Bool(b) => format!("{b}"),
                Literal::Int(i) => format!("{i}i"),
                Literal::Uint(u) => format!("{u}u"),
                Literal::Float(f) => format!("{f:?}f"),
                Literal::Int64(i) => format!("{i}l"),
                Literal::Uint64(u) => format!("{u}ul"),
                Literal::Double(d) => format!("{d:?}d"),
            },
            ExprKind::Load(p) => format!("load.{ty}({})", self.place(p)),
            ExprKind::Compose(parts) => format!("{ty}({})", self.list(parts)),
            ExprKind::Splat(v) => format!("splat.{ty}({})", self.expr(*v)),
            ExprKind::Swizzle(v, c) => {
                let c: String = c.iter().map(|c| COMPONENTS[*c as usize]).collect();
                format!("swizzle.{ty}({}, {c})", self.expr(*v))
            }
            ExprKind::Unary(op, v) => {
                let name = match op {
                    UnaryOp::Neg => "neg",
                    UnaryOp::Not => "not",
                    UnaryOp::BitNot => "bitnot",
                };
                format!("{name}.{ty}({})", self.expr(*v))
            }
            ExprKind::Binary(op, a, b) => {
                format!("{}.{ty}({}, {})", op.name(), self.expr(*a), self.expr(*b))
            }
            ExprKind::Convert(v) => format!("convert.{ty}({})", self.expr(*v)),
            ExprKind::Select(c, a, b) => format!(
                "select.{ty}({}, {}, {})",
                self.expr(*c),
                self.expr(*a),
                self.expr(*b)
            ),
            ExprKind::Math(f, args) => format!("{}.{ty}({})", f.name(), self.list(args)),
            ExprKind::SystemValue(i) => {
                format!("sysval.{ty}({})", i.name())
            }
            ExprKind::MatrixResize(m) => format!("resize.{ty}({})", self.expr(*m)),
            ExprKind::ResourceSlot(g) => format!("resource_slot({})", self.m.global(*g).name),
            ExprKind::ResourceInfo(g, what) => {
                format!("resource_info.{ty}({}, {what:?})", self.m.global(*g).name)
            }
            ExprKind::RawLoad(g, a) => format!(
                "raw_load.{ty}({}, {})",
                self.m.global(*g).name,
                self.expr(*a)
            ),
            ExprKind::Gather {
                texture,
                sampler,
                uv,
                channel,
                compare,
            } => format!(
                "gather{}.{ty}({}, {}, {}, {}{})",
                if compare.is_some() { "_cmp" } else { "" },
                self.m.global(*texture).name,
                self.m.global(*sampler).name,
                self.expr(*uv),
                ["r", "g", "b", "a"][*channel as usize & 3],
                compare
                    .map(|c| format!(", {}", self.expr(c)))
                    .unwrap_or_default()
            ),
            ExprKind::SampleCmp {
                texture,
                sampler,
                uv,
                compare,
            } => format!(
                "sample_cmp.{ty}({}, {}, {}, {})",
                self.m.global(*texture).name,
                self.m.global(*sampler).name,
                self.expr(*uv),
                self.expr(*compare)
            ),
            ExprKind::Sample {
                texture,
                sampler,
                uv,
                lod,
            } => format!(
                "sample.{ty}({}, {}, {}, {})",
                self.m.global(*texture).name,
                self.m.global(*sampler).name,
                self.expr(*uv),
                self.expr(*lod)
            ),
            ExprKind::TextureLoad(g, c) => {
                format!(
                    "texture_load.{ty}({}, {})",
                    self.m.global(*g).name,
                    self.expr(*c)
                )
            }
        }
    }

    fn list(&self, ids: &[ExprId]) -> String {
        ids.iter()
            .map(|i| self.expr(*i))
            .collect::<Vec<_>>()
            .join(", ")
    }
}
