//! Diagnostics in the formats CI tools read, and reflection as JSON.

use dxr_abi::{BindingKind, Reflection};
use dxr_diag::{Diagnostic, SourceMap};
use serde_json::{json, Value};

/// How `dxr-run check` prints diagnostics.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// clang-style: location, source line and carets.
    Human,
    /// `file:line:col: severity: message [code]`
    Gnu,
    /// `file(line,col): severity CODE: message`
    Msvc,
    /// One JSON document with every diagnostic (`"schema": 1`).
    Json,
    /// SARIF 2.1.0, for GitHub code scanning.
    Sarif,
    /// GitHub Actions workflow commands (`::error file=…::message`).
    Github,
}

/// The version of the JSON diagnostics and reflection formats.
pub const JSON_SCHEMA: u32 = 1;

/// A diagnostic with its resolved positions.
struct Located {
    file: String,
    line: u32,
    column: u32,
    end_line: u32,
    end_column: u32,
}

/// Positions as `#line` presents them (machine formats report where the code claims to be).
fn locate(sources: &SourceMap, d: &Diagnostic) -> Located {
    let (file, s) = sources.presumed(d.span.file, d.span.start);
    let (_, e) = sources.presumed(d.span.file, d.span.end.max(d.span.start));
    Located {
        file,
        line: s.line,
        column: s.column,
        end_line: e.line,
        end_column: e
            .column
            .max(s.column + if e.line == s.line { 1 } else { 0 }),
    }
}

/// One file's diagnostics in a line-oriented format (human, gnu, msvc, github).
pub fn render_lines(format: Format, sources: &SourceMap, diags: &[Diagnostic]) -> String {
    let mut out = String::new();
    for d in diags {
        let l = locate(sources, d);
        let sev = d.severity.as_str();
        match format {
            Format::Human => out.push_str(&sources.render(d)),
            Format::Gnu => out.push_str(&format!("{}\n", sources.render_short(d))),
            Format::Msvc => out.push_str(&format!(
                "{}({},{}): {sev} {}: {}\n",
                l.file, l.line, l.column, d.code, d.message
            )),
            Format::Github => {
                let cmd = match d.severity {
                    dxr_diag::Severity::Error => "error",
                    dxr_diag::Severity::Warning => "warning",
                    dxr_diag::Severity::Note => "notice",
                };
                let mut msg = d.message.clone();
                for n in &d.notes {
                    msg.push('\n');
                    msg.push_str(n);
                }
                out.push_str(&format!(
                    "::{cmd} file={},line={},col={},endLine={},endColumn={},title={}::{}\n",
                    escape_property(&l.file),
                    l.line,
                    l.column,
                    l.end_line,
                    l.end_column,
                    escape_property(d.code),
                    escape_data(&msg)
                ));
            }
            Format::Json | Format::Sarif => {}
        }
    }
    if format == Format::Human {
        out.push_str(&crate::count_line(diags));
    }
    out
}

fn escape_data(s: &str) -> String {
    s.replace('%', "%25")
        .replace('\r', "%0D")
        .replace('\n', "%0A")
}

fn escape_property(s: &str) -> String {
    escape_data(s).replace(':', "%3A").replace(',', "%2C")
}

/// Every file's diagnostics as one JSON document.
pub fn json(all: &[(SourceMap, Vec<Diagnostic>)]) -> Value {
    let mut items = Vec::new();
    for (sources, diags) in all {
        for d in diags {
            let l = locate(sources, d);
            items.push(json!({
                "file": l.file,
                "line": l.line,
                "column": l.column,
                "end_line": l.end_line,
                "end_column": l.end_column,
                "severity": d.severity.as_str(),
                "code": d.code,
                "message": d.message,
                "label": d.label,
                "notes": d.notes,
            }));
        }
    }
    let errors = items.iter().filter(|i| i["severity"] == "error").count();
    json!({
        "schema": JSON_SCHEMA,
        "tool": "dxr-run",
        "version": env!("CARGO_PKG_VERSION"),
        "errors": errors,
        "warnings": items.len() - errors,
        "diagnostics": items,
    })
}

/// Every file's diagnostics as a SARIF 2.1.0 log.
pub fn sarif(all: &[(SourceMap, Vec<Diagnostic>)]) -> Value {
    let mut results = Vec::new();
    let mut rules: Vec<&str> = Vec::new();
    for (sources, diags) in all {
        for d in diags {
            let l = locate(sources, d);
            if !rules.contains(&d.code) {
                rules.push(d.code);
            }
            let level = match d.severity {
                dxr_diag::Severity::Error => "error",
                dxr_diag::Severity::Warning => "warning",
                dxr_diag::Severity::Note => "note",
            };
            let mut text = d.message.clone();
            for n in &d.notes {
                text.push('\n');
                text.push_str(n);
            }
            results.push(json!({
                "ruleId": d.code,
                "level": level,
                "message": { "text": text },
                "locations": [{
                    "physicalLocation": {
                        "artifactLocation": { "uri": l.file.replace('\\', "/") },
                        "region": {
                            "startLine": l.line,
                            "startColumn": l.column,
                            "endLine": l.end_line,
                            "endColumn": l.end_column,
                        }
                    }
                }],
            }));
        }
    }
    rules.sort();
    let rules: Vec<Value> = rules
        .iter()
        .map(|r| {
            json!({
                "id": r,
                // helpUri must be an absolute URI; the catalogue is a file of the project.
                "help": { "text": format!("{r} is described in spec/diagnostics.md of dxr-run.") },
            })
        })
        .collect();
    json!({
        "$schema": "https://json.schemastore.org/sarif-2.1.0.json",
        "version": "2.1.0",
        "runs": [{
            "tool": {
                "driver": {
                    "name": "dxr-run",
                    "version": env!("CARGO_PKG_VERSION"),
                    "informationUri": "https://example.invalid/dxr-run",
                    "rules": rules,
                }
            },
            "results": results,
        }]
    })
}

fn struct_json(s: &Option<dxr_abi::StructLayoutInfo>) -> Value {
    match s {
        None => Value::Null,
        Some(s) => json!({ "name": s.name, "size": s.size }),
    }
}

/// Entry points, their interface types and the resource bindings, for `dxr-run reflect --json`.
pub fn reflection_json(file: &str, r: &Reflection) -> Value {
    let entries: Vec<Value> = r
        .entries
        .iter()
        .map(|e| {
            let mut v = json!({
                "name": e.name,
                "stage": e.stage.attribute_name(),
                "payload": struct_json(&e.payload),
                "attributes": struct_json(&e.attributes),
                "shader_model": format!("{}.{}", e.shader_model.0, e.shader_model.1),
            });
            if e.stage == dxr_abi::Stage::Compute {
                v["numthreads"] = json!(e.numthreads);
            }
            v
        })
        .collect();
    let bindings: Vec<Value> = r
        .bindings
        .iter()
        .map(|b| {
            let (kind, extra) = match &b.kind {
                BindingKind::ConstantBuffer { size, fields } => (
                    "cbuffer",
                    json!({
                        "size": size,
                        "fields": fields.iter().map(|f| json!({"name": f.name, "offset": f.offset, "type": f.ty.hlsl()})).collect::<Vec<_>>(),
                    }),
                ),
                BindingKind::AccelerationStructure => ("acceleration_structure", json!({})),
                BindingKind::RwTexture2D { texel } => ("rwtexture2d", json!({ "texel": texel.hlsl() })),
                BindingKind::Texture2D { texel } => ("texture2d", json!({ "texel": texel.hlsl() })),
                BindingKind::Texture { shape, texel, writable } => (shape.hlsl(), json!({ "texel": texel.hlsl(), "writable": writable })),
                BindingKind::Sampler => ("sampler", json!({})),
                BindingKind::Buffer { stride, writable, hlsl, .. } => {
                    ("buffer", json!({ "type": hlsl, "stride": stride, "writable": writable }))
                }
                BindingKind::ByteAddressBuffer { writable } => ("byte_address_buffer", json!({ "writable": writable })),
            };
            let register = b.register.map(|r| json!({ "class": r.class.to_string(), "index": r.index, "space": r.space }));
            let mut v = json!({ "name": b.name, "slot": b.slot, "kind": kind, "register": register });
            if let (Value::Object(m), Value::Object(e)) = (&mut v, extra) {
                m.extend(e);
            }
            v
        })
        .collect();
    let subobjects: Vec<Value> = r
        .subobjects
        .iter()
        .map(|s| {
            let args: Vec<Value> = s
                .args
                .iter()
                .map(|a| match a {
                    dxr_abi::SubobjectArg::Str(t) => json!(t),
                    dxr_abi::SubobjectArg::Int(i) => json!(i),
                })
                .collect();
            json!({ "kind": s.kind, "name": s.name, "args": args })
        })
        .collect();
    json!({
        "schema": JSON_SCHEMA,
        "file": file,
        "entry_points": entries,
        "bindings": bindings,
        "subobjects": subobjects,
    })
}

/// Joins reports of `dxr-run check` written in one format by shards of one check: JSON
/// (diagnostics concatenated, counts summed) or SARIF 2.1.0 (results concatenated, rules
/// united). Diagnostics are ordered by file, each file's in the order its shard reported them.
pub fn merge_reports(docs: &[Value]) -> Result<Value, String> {
    let first = docs.first().ok_or("no reports to merge")?;
    let file_of = |v: &Value, sarif: bool| -> String {
        if sarif {
            v["locations"][0]["physicalLocation"]["artifactLocation"]["uri"]
                .as_str()
                .unwrap_or("")
                .to_string()
        } else {
            v["file"].as_str().unwrap_or("").to_string()
        }
    };
    if first.get("runs").is_some() {
        let mut results = Vec::new();
        let mut rules: Vec<Value> = Vec::new();
        for (i, d) in docs.iter().enumerate() {
            let run = d["runs"]
                .get(0)
                .filter(|_| d["version"] == "2.1.0")
                .ok_or(format!(
                    "report {} is not a SARIF 2.1.0 log with a run",
                    i + 1
                ))?;
            if run["tool"]["driver"]["name"] != "dxr-run" {
                return Err(format!("report {} was not written by dxr-run", i + 1));
            }
            results.extend(run["results"].as_array().cloned().unwrap_or_default());
            for r in run["tool"]["driver"]["rules"]
                .as_array()
                .cloned()
                .unwrap_or_default()
            {
                if !rules.iter().any(|x| x["id"] == r["id"]) {
                    rules.push(r);
                }
            }
        }
        results.sort_by_key(|r| file_of(r, true));
        rules.sort_by_key(|r| r["id"].as_str().unwrap_or("").to_string());
        let mut out = first.clone();
        out["runs"][0]["results"] = Value::Array(results);
        out["runs"][0]["tool"]["driver"]["rules"] = Value::Array(rules);
        return Ok(out);
    }
    let mut items = Vec::new();
    for (i, d) in docs.iter().enumerate() {
        if d["schema"] != JSON_SCHEMA || d["tool"] != "dxr-run" {
            return Err(format!(
                "report {} is neither dxr-run's JSON (schema {JSON_SCHEMA}) nor SARIF",
                i + 1
            ));
        }
        items.extend(d["diagnostics"].as_array().cloned().unwrap_or_default());
    }
    items.sort_by_key(|v| file_of(v, false));
    let errors = items.iter().filter(|i| i["severity"] == "error").count();
    Ok(json!({
        "schema": JSON_SCHEMA,
        "tool": "dxr-run",
        "version": env!("CARGO_PKG_VERSION"),
        "errors": errors,
        "warnings": items.len() - errors,
        "diagnostics": items,
    }))
}
