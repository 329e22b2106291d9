//! The `dxr-run` binary end to end: exit codes, diagnostics and the rendered sample.

mod common;
use common::{dxr_run, scratch, workspace};

use std::path::PathBuf;

fn temp(name: &str) -> PathBuf {
    scratch("dxr-run-cli", name)
}

#[test]
fn verbatim_slide_gives_three_errors_with_suggestions() {
    let (code, _, err) = dxr_run(&["check", "hlsl-tests/sema/slide-verbatim.hlsl"]);
    assert_eq!(code, 1, "{err}");
    for want in [
        "did you mean `RWTexture2D`?",
        "did you mean `wsCamW`?",
        "did you mean `BuiltInTriangleIntersectionAttributes`?",
    ] {
        assert!(err.contains(want), "missing `{want}` in:\n{err}");
    }
    assert_eq!(err.matches("error[").count(), 3, "{err}");
    assert!(err.contains("slide-verbatim.hlsl:9:1"), "{err}");
    assert!(err.contains("error: 3 errors generated"), "{err}");
}

#[test]
fn check_is_clean_on_the_sample_and_prints_gnu_lines() {
    let (code, _, err) = dxr_run(&["check", "samples/pinhole/pinhole.hlsl"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let (code, _, err) = dxr_run(&[
        "check",
        "--diagnostics-format",
        "gnu",
        "hlsl-tests/syntax/two-syntax-errors.hlsl",
    ]);
    assert_eq!(code, 1);
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 2, "{err}");
    assert!(
        lines[0].starts_with("hlsl-tests/syntax/two-syntax-errors.hlsl:4:13: error: syntax error"),
        "{err}"
    );
}

#[test]
fn render_sample_writes_red_on_blue() {
    let out = temp("pinhole.png");
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/pinhole",
        "-o",
        out.to_str().unwrap(),
        "--width",
        "96",
        "--height",
        "64",
    ]);
    assert_eq!(code, 0, "{err}");
    let img = image::open(&out).expect("a PNG").to_rgba8();
    assert_eq!(img.dimensions(), (96, 64));
    assert_eq!(img.get_pixel(48, 32).0, [255, 0, 0, 255]);
    assert_eq!(img.get_pixel(0, 0).0, [0, 0, 255, 255]);
    assert_eq!(img.get_pixel(95, 63).0, [0, 0, 255, 255]);
}

#[test]
fn render_an_hlsl_file_with_the_embedded_scene() {
    let out = temp("embedded.png");
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/pinhole/pinhole.hlsl",
        "-o",
        out.to_str().unwrap(),
        "--width",
        "32",
        "--height",
        "32",
        "--quiet",
    ]);
    assert_eq!((code, err.as_str()), (0, ""));
    let img = image::open(&out).unwrap().to_rgba8();
    assert_eq!(img.get_pixel(16, 16).0, [255, 0, 0, 255]);
    assert_eq!(img.get_pixel(1, 1).0, [0, 0, 255, 255]);
}

#[test]
fn a_wrong_run_file_key_is_exit_3_naming_the_key() {
    let dir = temp("badkey");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(
        workspace().join("samples/pinhole/pinhole.hlsl"),
        dir.join("pinhole.hlsl"),
    )
    .unwrap();
    std::fs::write(
        dir.join("run.toml"),
        "shader = \"pinhole.hlsl\"\n[dispatch]\nwidht = 4\n",
    )
    .unwrap();
    let (code, _, err) = dxr_run(&[
        "render",
        dir.to_str().unwrap(),
        "-o",
        temp("x.png").to_str().unwrap(),
    ]);
    assert_eq!(code, 3, "{err}");
    assert!(err.contains("widht") && err.contains("run.toml"), "{err}");
}

#[test]
fn compile_errors_in_render_are_exit_1() {
    let (code, _, err) = dxr_run(&[
        "render",
        "hlsl-tests/sema/slide-verbatim.hlsl",
        "-o",
        temp("y.png").to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("unknown type `RWTexture`"), "{err}");
}

#[test]
fn missing_file_is_exit_3() {
    let (code, _, err) = dxr_run(&["check", "no/such/file.hlsl"]);
    assert_eq!(code, 3, "{err}");
    let (code, _, _) = dxr_run(&["render", "no/such/file.hlsl"]);
    assert_eq!(code, 3);
}

#[test]
fn usage_errors_are_exit_2() {
    let (code, _, _) = dxr_run(&["render"]);
    assert_eq!(code, 2);
}

#[test]
fn stage_table_spec_is_current() {
    let (code, table, _) = dxr_run(&["stage-table"]);
    assert_eq!(code, 0);
    let committed =
        std::fs::read_to_string(workspace().join("spec/stages.md")).expect("spec/stages.md exists");
    assert_eq!(
        committed, table,
        "spec/stages.md is stale: run `cargo run -p dxr-run -- stage-table > spec/stages.md`"
    );
}

#[test]
fn machine_readable_formats() {
    let f = "hlsl-tests/sema/slide-typo-wsCamZ.hlsl";
    let (code, _, err) = dxr_run(&["check", "--diagnostics-format", "msvc", f]);
    assert_eq!(code, 1);
    assert_eq!(err.trim(), "hlsl-tests/sema/slide-typo-wsCamZ.hlsl(6,46): error E0200: cannot find `wsCamZ` in this scope");

    let (code, out, _) = dxr_run(&["check", "--diagnostics-format", "github", f]);
    assert_eq!(code, 1);
    assert!(out.starts_with("::error file=hlsl-tests/sema/slide-typo-wsCamZ.hlsl,line=6,col=46,endLine=6,endColumn=52,title=E0200::cannot find `wsCamZ`"), "{out}");

    let (code, out, _) = dxr_run(&[
        "check",
        "--diagnostics-format",
        "json",
        f,
        "samples/pinhole/pinhole.hlsl",
    ]);
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    assert_eq!(v["schema"], 1);
    assert_eq!(v["errors"], 1);
    assert_eq!(v["diagnostics"][0]["code"], "E0200");
    assert_eq!(v["diagnostics"][0]["line"], 6);
    assert_eq!(
        v["diagnostics"][0]["notes"][0],
        "help: did you mean `wsCamW`?"
    );
}

#[test]
fn sarif_has_the_required_structure() {
    // The properties SARIF 2.1.0 requires for what dxr-run emits (version, runs, tool.driver.name,
    // result.message.text, 1-based regions, known levels).
    let (code, out, _) = dxr_run(&[
        "check",
        "--diagnostics-format",
        "sarif",
        "hlsl-tests/sema/slide-verbatim.hlsl",
    ]);
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    assert_eq!(v["version"], "2.1.0");
    let run = &v["runs"][0];
    assert_eq!(run["tool"]["driver"]["name"], "dxr-run");
    let results = run["results"].as_array().unwrap();
    assert_eq!(results.len(), 3);
    let rules: Vec<&str> = run["tool"]["driver"]["rules"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["id"].as_str().unwrap())
        .collect();
    for r in results {
        assert!(["error", "warning", "note", "none"].contains(&r["level"].as_str().unwrap()));
        assert!(r["message"]["text"].as_str().is_some_and(|t| !t.is_empty()));
        assert!(rules.contains(&r["ruleId"].as_str().unwrap()));
        let region = &r["locations"][0]["physicalLocation"]["region"];
        for k in ["startLine", "startColumn", "endLine", "endColumn"] {
            assert!(
                region[k].as_u64().is_some_and(|n| n >= 1),
                "{k} in {region}"
            );
        }
        assert!(
            r["locations"][0]["physicalLocation"]["artifactLocation"]["uri"]
                .as_str()
                .unwrap()
                .ends_with("slide-verbatim.hlsl")
        );
    }
}

#[test]
fn dxc_style_flags() {
    let ok = "samples/pinhole/pinhole.hlsl";
    let (code, _, err) = dxr_run(&[
        "check",
        "-T",
        "lib_6_3",
        "-HV",
        "2021",
        "-E",
        "PinholeCamera",
        ok,
    ]);
    assert_eq!((code, err.as_str()), (0, ""));
    let (code, _, err) = dxr_run(&["check", "-T", "ps_6_0", ok]);
    assert_eq!(code, 2, "{err}");
    // A `[numthreads]` function without `[shader("compute")]`: the entry of a compute target,
    // a helper (W0011) in a library, as DXC takes them.
    let cs = temp("numthreads-helper.hlsl");
    std::fs::write(
        &cs,
        "RWStructuredBuffer<uint> Out;\n[numthreads(8, 1, 1)]\nvoid CS(uint i : SV_GroupIndex) { Out[i] = i; }\n",
    )
    .unwrap();
    let cs = cs.to_str().unwrap();
    let (code, _, err) = dxr_run(&["check", "-T", "cs_6_0", cs]);
    assert_eq!((code, err.as_str()), (0, ""));
    let (code, _, err) = dxr_run(&["check", "-T", "cs_6_6", "-E", "CS", cs]);
    assert_eq!((code, err.as_str()), (0, ""));
    let (code, _, err) = dxr_run(&["check", "-T", "lib_6_6", cs]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning[W0011]: `CS` has `[numthreads]` but no `[shader(\"compute\")]`: in a library it is not an entry point"), "{err}");
    // `half` is 32-bit without -enable-16bit-types (as in DXC) and a 16-bit type with it.
    let h = temp("half.hlsl");
    std::fs::write(
        &h,
        "RWStructuredBuffer<float> Out;\n[numthreads(1, 1, 1)]\nvoid CS() { half b = 1; Out[0] = b; }\n",
    )
    .unwrap();
    let h = h.to_str().unwrap();
    let (code, _, err) = dxr_run(&["check", h]);
    assert_eq!((code, err.as_str()), (0, ""));
    let (code, _, err) = dxr_run(&["check", "-enable-16bit-types", h]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("error[E0211]: `half` is not supported yet"),
        "{err}"
    );
    assert!(err.contains("16-bit float (SM 6.2)"), "{err}");
    let (code, _, err) = dxr_run(&["check", "-E", "NoSuchEntry", ok]);
    assert_eq!(code, 1);
    assert!(err.contains("no entry point named `NoSuchEntry`"), "{err}");
    // A warning fails the check only with -WX.
    let w = temp("warn.hlsl");
    std::fs::write(&w, "float2 f(float3 v) { return v; }\n").unwrap();
    let (code, _, err) = dxr_run(&["check", w.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("W0001"), "{err}");
    let (code, _, _) = dxr_run(&["check", "-WX", w.to_str().unwrap()]);
    assert_eq!(code, 1);
}

#[test]
fn reflect_json() {
    let (code, out, err) = dxr_run(&[
        "reflect",
        "--json",
        "hlsl-tests/run/d3d12-sample-style.hlsl",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let entries = v["entry_points"].as_array().unwrap();
    let ch = entries
        .iter()
        .find(|e| e["name"] == "MyClosestHitShader")
        .unwrap();
    assert_eq!(ch["stage"], "closesthit");
    assert_eq!(ch["payload"]["name"], "RayPayload");
    assert_eq!(ch["payload"]["size"], 16);
    assert_eq!(ch["attributes"]["size"], 8);
    assert_eq!(ch["shader_model"], "6.3");
    // The shader model an entry's features need: 6.9 for hit objects, 6.5 for RayQuery.
    let (code, out, err) = dxr_run(&["reflect", "--json", "hlsl-tests/run/ser-invoke.hlsl"]);
    assert_eq!(code, 0, "{err}");
    let ser: serde_json::Value = serde_json::from_str(&out).unwrap();
    let sm = |name: &str| {
        ser["entry_points"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["name"] == name)
            .unwrap()["shader_model"]
            .clone()
    };
    assert_eq!(sm("RG"), "6.9");
    assert_eq!(sm("CH_A"), "6.3");
    for (file, want) in [
        ("hlsl-tests/run/compute-ray-query.hlsl", "6.5"),
        ("hlsl-tests/run/omm-ray-query.hlsl", "6.9"),
    ] {
        let (_, out, _) = dxr_run(&["reflect", "--json", file]);
        let rq: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(rq["entry_points"][0]["shader_model"], want, "{file}");
    }
    let b = v["bindings"].as_array().unwrap();
    let verts = b.iter().find(|b| b["name"] == "Vertices").unwrap();
    assert_eq!(verts["register"]["class"], "t");
    assert_eq!(verts["register"]["index"], 2);
    assert_eq!(verts["stride"], 24);
    // Subobjects and compute group sizes are reflected too.
    let (_, out, _) = dxr_run(&["reflect", "--json", "hlsl-tests/run/subobjects.hlsl"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let hg = v["subobjects"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["kind"] == "TriangleHitGroup")
        .unwrap();
    assert_eq!(hg["args"], serde_json::json!(["AH", "CH"]));
    let (_, out, _) = dxr_run(&[
        "reflect",
        "--json",
        "hlsl-tests/run/compute-system-values.hlsl",
    ]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(
        v["entry_points"][0]["numthreads"],
        serde_json::json!([2, 2, 1])
    );
    // Constant-buffer offsets follow `#pragma pack_matrix` and DXC's 64-bit rules.
    let field_offset = |v: &serde_json::Value, cb: &str, f: &str| {
        v["bindings"]
            .as_array()
            .unwrap()
            .iter()
            .find(|b| b["name"] == cb)
            .and_then(|b| b["fields"].as_array())
            .and_then(|fs| fs.iter().find(|x| x["name"] == f))
            .map(|x| x["offset"].clone())
            .unwrap_or_default()
    };
    let (_, out, _) = dxr_run(&["reflect", "--json", "hlsl-tests/run/pack-matrix.hlsl"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(field_offset(&v, "Before", "afterA"), 40);
    assert_eq!(field_offset(&v, "After", "afterB"), 28);
    assert_eq!(field_offset(&v, "After", "C"), 32);
    let (_, out, _) = dxr_run(&[
        "reflect",
        "--json",
        "hlsl-tests/run/buffers-cbuffers-64bit.hlsl",
    ]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(field_offset(&v, "Constants", "y"), 8);
    assert_eq!(field_offset(&v, "Constants", "z"), 16);
    assert_eq!(field_offset(&v, "Constants", "w"), 40);
    let items = v["bindings"]
        .as_array()
        .unwrap()
        .iter()
        .find(|b| b["name"] == "Items")
        .unwrap();
    assert_eq!(items["stride"], 32);
}

#[test]
fn compare_mode_catches_a_one_pixel_change() {
    let golden = temp("golden.png");
    let args = ["--width", "24", "--height", "16", "--quiet"];
    let mut a = vec!["render", "samples/pinhole", "-o", golden.to_str().unwrap()];
    a.extend(args);
    assert_eq!(dxr_run(&a).0, 0);
    // The same render matches.
    let again = temp("again.png");
    let mut b = vec![
        "render",
        "samples/pinhole",
        "-o",
        again.to_str().unwrap(),
        "--compare",
        golden.to_str().unwrap(),
    ];
    b.extend(args);
    let (code, _, err) = dxr_run(&b);
    assert_eq!((code, err.as_str()), (0, ""));
    // One changed pixel fails, names the place and writes a difference image.
    let mut img = image::open(&golden).unwrap().to_rgba8();
    img.put_pixel(3, 2, image::Rgba([0, 255, 0, 255]));
    let edited = temp("edited.png");
    img.save(&edited).unwrap();
    let mut c = vec![
        "render",
        "samples/pinhole",
        "-o",
        again.to_str().unwrap(),
        "--compare",
        edited.to_str().unwrap(),
    ];
    c.extend(args);
    let (code, _, err) = dxr_run(&c);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("1 pixels differ") && err.contains("at (3, 2)"),
        "{err}"
    );
    assert!(again.with_extension("diff.png").is_file());
    // Within tolerance passes.
    c.extend(["--tolerance", "255"]);
    assert_eq!(dxr_run(&c).0, 0);
}

#[test]
fn exr_output_set_overrides_and_buffer_dumps() {
    let exr = temp("out.exr");
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/pinhole",
        "-o",
        exr.to_str().unwrap(),
        "--set",
        "dispatch.width=8",
        "--set",
        "dispatch.height=4",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let img = image::open(&exr).unwrap().to_rgba32f();
    assert_eq!(img.dimensions(), (8, 4));
    assert_eq!(img.get_pixel(0, 0).0, [0.0, 0.0, 1.0, 1.0]);
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/pinhole",
        "-o",
        exr.to_str().unwrap(),
        "--set",
        "dispatch.widht=8",
    ]);
    assert_eq!(code, 3);
    assert!(err.contains("widht"), "{err}");
    let dump = temp("counter.json");
    let png = temp("b.png");
    let (code, _, err) = dxr_run(&[
        "render",
        "hlsl-tests/run/buffers-textures.hlsl",
        "-o",
        png.to_str().unwrap(),
        "--dump",
        &format!("Counter={}", dump.display()),
        "--width",
        "4",
        "--height",
        "1",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(std::fs::read_to_string(&dump).unwrap().trim(), "[10]");
}

#[test]
fn sarif_validates_against_the_official_schema() {
    // The SARIF 2.1.0 JSON schema as published by OASIS (tests/data), checked with a JSON Schema
    // validator, for a file with errors and notes and for a warnings-only file.
    let schema_text = std::fs::read_to_string(
        workspace().join("tools/dxr-run/tests/data/sarif-schema-2.1.0.json"),
    )
    .expect("schema file");
    let schema: serde_json::Value = serde_json::from_str(&schema_text).unwrap();
    let id = schema["$id"].as_str().unwrap().to_string();
    let mut compiler = boon::Compiler::new();
    compiler.add_resource(&id, schema).unwrap();
    let mut schemas = boon::Schemas::new();
    let index = compiler.compile(&id, &mut schemas).unwrap();
    for (file, expect_code) in [
        ("hlsl-tests/sema/slide-verbatim.hlsl", 1),
        ("hlsl-tests/sema/warnings.hlsl", 0),
        ("hlsl-tests/sema/recursion.hlsl", 1),
    ] {
        let (code, out, _) = dxr_run(&["check", "--diagnostics-format", "sarif", file]);
        assert_eq!(code, expect_code, "{file}");
        let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
        if let Err(e) = schemas.validate(&v, index) {
            panic!("{file}: the SARIF output does not match the schema: {e:#}");
        }
    }
    // And the validator does reject a broken log (so the check above can fail).
    let (_, out, _) = dxr_run(&[
        "check",
        "--diagnostics-format",
        "sarif",
        "hlsl-tests/sema/slide-verbatim.hlsl",
    ]);
    let mut v: serde_json::Value = serde_json::from_str(&out).unwrap();
    v["runs"][0]["results"][0]["level"] = serde_json::Value::from("fatal");
    assert!(schemas.validate(&v, index).is_err());
}

#[test]
fn check_builds_the_pipeline_of_a_run_file() {
    // A run file given to `check` has its shader tables checked too: here a miss shader whose
    // payload differs from the one every TraceRay passes (E0500, exit 1).
    let dir = temp("check-run");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(
        workspace().join("hlsl-tests/run/payload-type-mismatch.hlsl"),
        dir.join("s.hlsl"),
    )
    .unwrap();
    std::fs::write(
        dir.join("run.toml"),
        "shader = \"s.hlsl\"\n[pipeline]\nmiss = [\"Miss\"]\n",
    )
    .unwrap();
    let run = dir.join("run.toml");
    let (code, _, err) = dxr_run(&[
        "check",
        "--diagnostics-format",
        "gnu",
        run.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("run.toml:2:1: error: miss shader `Miss` takes payload `Other` (20 bytes), but every TraceRay in the library passes `Payload` (16 bytes) [E0500]"),
        "{err}"
    );
    // The sample's run file is consistent.
    let (code, _, err) = dxr_run(&["check", "samples/pinhole"]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn dispatch_mode_dumps_structured_json() {
    // `render FILE --dispatch` runs a compute (or ray-generation) entry with no scene and dumps
    // buffers as JSON: numbers, arrays for vectors, objects for structs.
    let shader = temp("dump.hlsl");
    std::fs::write(
        &shader,
        r#"
struct Rec { uint id; float2 uv; int neg; };
RWStructuredBuffer<Rec> Recs;
RWStructuredBuffer<float3> Dirs;
RaytracingAccelerationStructure scene;
[numthreads(2, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    Rec r;
    r.id = id.x;
    r.uv = float2(id.x * 0.5, 1);
    r.neg = -(int)id.x;
    Recs[id.x] = r;
    RayQuery<RAY_FLAG_NONE> q;
    RayDesc ray = (RayDesc)0;
    ray.Direction = float3(0, 0, 1);
    ray.TMax = 1e30;
    q.TraceRayInline(scene, 0, 0xFF, ray);
    q.Proceed();
    // Every ray misses the empty scene.
    Dirs[id.x] = float3(id.x, q.CommittedStatus(), -1);
}
"#,
    )
    .unwrap();
    let recs = temp("recs.json");
    let dirs = temp("dirs.json");
    let (code, _, err) = dxr_run(&[
        "render",
        shader.to_str().unwrap(),
        "--dispatch",
        "2x1x1",
        "--buffer",
        "Dirs=5",
        "--dump",
        &format!("Recs={}", recs.display()),
        "--dump",
        &format!("Dirs={}", dirs.display()),
    ]);
    assert_eq!(code, 0, "{err}");
    let recs: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&recs).unwrap()).unwrap();
    // Two groups of two threads: four records, the default of one element per thread.
    assert_eq!(
        recs,
        serde_json::json!([
            {"id": 0, "uv": [0.0, 1.0], "neg": 0},
            {"id": 1, "uv": [0.5, 1.0], "neg": -1},
            {"id": 2, "uv": [1.0, 1.0], "neg": -2},
            {"id": 3, "uv": [1.5, 1.0], "neg": -3},
        ])
    );
    let dirs: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&dirs).unwrap()).unwrap();
    assert_eq!(
        dirs,
        serde_json::json!([
            [0.0, 0.0, -1.0],
            [1.0, 0.0, -1.0],
            [2.0, 0.0, -1.0],
            [3.0, 0.0, -1.0],
            [0.0, 0.0, 0.0],
        ])
    );
    // A bad grid and a --buffer naming nothing writable are exit 3 with the flag named.
    let (code, _, err) = dxr_run(&["render", shader.to_str().unwrap(), "--dispatch", "2y1"]);
    assert_eq!(code, 3, "{err}");
    assert!(err.contains("--dispatch 2y1"), "{err}");
    let (code, _, err) = dxr_run(&[
        "render",
        shader.to_str().unwrap(),
        "--dispatch",
        "1",
        "--buffer",
        "Nope=3",
    ]);
    assert_eq!(code, 3, "{err}");
    assert!(err.contains("--buffer Nope"), "{err}");
}

#[test]
fn a_missing_buffer_file_is_exit_3_naming_key_and_file() {
    let shader = temp("missing-buffer.hlsl");
    std::fs::write(
        &shader,
        "/*@run\n[buffers.Data]\nfile = \"nowhere.bin\"\n*/\nStructuredBuffer<uint> Data;\nRWStructuredBuffer<uint> Out;\n[numthreads(1, 1, 1)]\nvoid CS() { Out[0] = Data[0]; }\n",
    )
    .unwrap();
    let (code, _, err) = dxr_run(&["render", shader.to_str().unwrap(), "--dispatch", "1"]);
    assert_eq!(code, 3, "{err}");
    assert!(
        err.contains("[buffers.Data]") && err.contains("nowhere.bin"),
        "{err}"
    );
}

#[test]
fn line_directives_set_presumed_locations() {
    // `#line N "file"` makes the following lines present as N, N + 1, … of "file" in every
    // format; a later `#line N` keeps the name. The human format shows the real snippet with
    // the presumed location as a note.
    let shader = temp("line.hlsl");
    std::fs::write(
        &shader,
        "[shader(\"raygeneration\")] void RG() {\n#line 100 \"generated.hlsl\"\n    float b = undefinedName;\n#line 7\n    float c = alsoUndefined;\n}\n",
    )
    .unwrap();
    let (code, _, err) = dxr_run(&[
        "check",
        "--diagnostics-format",
        "gnu",
        shader.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("generated.hlsl:100:15: error: cannot find `undefinedName`"),
        "{err}"
    );
    assert!(
        err.contains("generated.hlsl:7:15: error: cannot find `alsoUndefined`"),
        "{err}"
    );
    let (_, out, _) = dxr_run(&[
        "check",
        "--diagnostics-format",
        "json",
        shader.to_str().unwrap(),
    ]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["diagnostics"][0]["file"], "generated.hlsl");
    assert_eq!(v["diagnostics"][0]["line"], 100);
    let (_, _, human) = dxr_run(&["check", shader.to_str().unwrap()]);
    assert!(human.contains("line.hlsl:3:15"), "{human}");
    assert!(
        human.contains("presumed location (#line): generated.hlsl:100:15"),
        "{human}"
    );
    let bad = temp("badline.hlsl");
    std::fs::write(&bad, "#line banana\n").unwrap();
    let (code, _, err) = dxr_run(&["check", bad.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("malformed `#line`"), "{err}");
}

#[test]
fn buffer_matrices_are_column_major_in_memory_and_row_by_row_in_dumps() {
    // DXC stores buffer matrices column by column: the raw dump shows that order, the JSON
    // dump rows.
    let bin = temp("written.bin");
    let json = temp("written.json");
    let (code, _, err) = dxr_run(&[
        "render",
        "hlsl-tests/run/buffer-matrix-layout.hlsl",
        "--dispatch",
        "1",
        "--buffer",
        "Out=10",
        "--buffer",
        "Written=1",
        "--buffer",
        "Records=1",
        "--dump",
        &format!("Written={}", bin.display()),
        "--dump",
        &format!("Written={}", json.display()),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let bytes = std::fs::read(&bin).unwrap();
    let words: Vec<f32> = bytes
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    assert_eq!(words, vec![1.0, 4.0, 2.0, 50.0, 3.0, 6.0]);
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(v, serde_json::json!([[[1.0, 2.0, 3.0], [4.0, 50.0, 6.0]]]));
}

#[test]
fn printf_goes_to_stdout_also_when_a_shader_faults() {
    // The log is on standard output, the status on standard error; a fault (exit 4) still
    // prints what the shaders printed before it, and --printf-at keeps one thread's lines.
    let shader = temp("printf-fault.hlsl");
    std::fs::write(
        &shader,
        "RWStructuredBuffer<uint> Out;\n[numthreads(1, 1, 1)]\nvoid CS(uint3 id : SV_DispatchThreadID) {\n    printf(\"thread %u of %d\\n\", id.x, 3);\n    Out[id.x] = 10 / (2 - id.x);\n    RayQuery<RAY_FLAG_NONE> q;\n    if (id.x == 2) { Out[0] = q.CandidateTriangleRayT(); }\n}\n",
    )
    .unwrap();
    let path = shader.to_str().unwrap();
    let (code, out, err) = dxr_run(&["render", path, "--dispatch", "3", "--buffer", "Out=3"]);
    assert_eq!(code, 4, "{err}");
    assert_eq!(
        out,
        "[0, 0, 0] CS: thread 0 of 3\n[1, 0, 0] CS: thread 1 of 3\n[2, 0, 0] CS: thread 2 of 3\n",
        "{err}"
    );
    assert!(err.contains("SV_DispatchThreadID (2, 0, 0)"), "{err}");
    let (_, out, _) = dxr_run(&[
        "render",
        path,
        "--dispatch",
        "3",
        "--buffer",
        "Out=3",
        "--printf-at",
        "1,0",
    ]);
    assert_eq!(out, "[1, 0, 0] CS: thread 1 of 3\n");
}

#[test]
fn trace_logs_one_pixel_and_only_its_printf_lines() {
    let shader = workspace().join("hlsl-tests/run/trace-one-pixel.hlsl");
    let out_png = temp("trace.png");
    let (code, out, err) = dxr_run(&[
        "render",
        shader.to_str().unwrap(),
        "--width",
        "2",
        "--height",
        "1",
        "--trace",
        "1,0",
        "-o",
        out_png.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("[1, 0, 0] trace:     any-hit `Cutout`: IgnoreHit\n"),
        "{out}"
    );
    assert!(
        out.contains("[1, 0, 0] RG: tracing from pixel 1\n"),
        "{out}"
    );
    assert!(!out.contains("pixel 0"), "{out}");
}

#[test]
fn an_endless_loop_stops_with_its_location() {
    let shader = workspace().join("hlsl-tests/run/endless-loop.hlsl");
    let (code, _, err) = dxr_run(&[
        "render",
        shader.to_str().unwrap(),
        "--dispatch",
        "2",
        "--loop-limit",
        "100000",
    ]);
    assert_eq!(code, 4, "{err}");
    assert!(
        err.contains("this dispatch thread ran more than 100000 loop iterations"),
        "{err}"
    );
    assert!(err.contains("endless-loop.hlsl:13:5"), "{err}");
}

/// Engine trees hold files with a UTF-8 byte-order mark and Latin-1 bytes in comments (DXC
/// reads both): the file checks, and an error in it still points at the right line and column.
#[test]
fn byte_order_mark_and_latin1_comments_are_read() {
    let shader = temp("bom-latin1.hlsl");
    let inc = temp("bom-latin1-inc.hlsli");
    let mut text =
        b"\xEF\xBB\xBF// caf\xE9 (Latin-1)\n#include \"bom-latin1-inc.hlsli\"\n".to_vec();
    text.extend_from_slice(
        b"RWStructuredBuffer<float> Out;\n[numthreads(1, 1, 1)] void CS() { Out[0] = K; }\n",
    );
    std::fs::write(&shader, &text).unwrap();
    std::fs::write(
        &inc,
        b"\xEF\xBB\xBF// \xA9 2024\nstatic const float K = 2;\n",
    )
    .unwrap();
    let (code, out, err) = dxr_run(&["check", shader.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}{err}");
    // An error after a BOM is located as the editor shows it.
    text.extend_from_slice(b"float bad() { return undefined_name; }\n");
    std::fs::write(&shader, &text).unwrap();
    let (code, _, err) = dxr_run(&["check", shader.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("bom-latin1.hlsl:5:22"), "{err}");
}

/// `#if X` after `-D X=` is an error, as in DXC: the condition expands to nothing.
#[test]
fn empty_preprocessor_condition_is_an_error() {
    let shader = temp("empty-if.hlsl");
    std::fs::write(
        &shader,
        "#if FEATURE\nstatic const float k = 1;\n#endif\nRWStructuredBuffer<float> Out;\n[numthreads(1, 1, 1)] void CS() { Out[0] = 1; }\n",
    )
    .unwrap();
    let path = shader.to_str().unwrap();
    let (code, _, err) = dxr_run(&["check", "-D", "FEATURE=", path]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("error[E0015]: `#if` with no expression"),
        "{err}"
    );
    assert!(err.contains("empty-if.hlsl:1:1"), "{err}");
    let (code, _, err) = dxr_run(&["check", "-D", "FEATURE", path]);
    assert_eq!(code, 0, "{err}");
}

/// `--error-limit N` shows the first N errors in source order and counts the rest.
#[test]
fn error_limit_shows_the_first_errors() {
    let shader = temp("error-limit.hlsl");
    std::fs::write(
        &shader,
        "RWStructuredBuffer<float> Out;\n[numthreads(1, 1, 1)]\nvoid CS() {\n    Out[0] = a;\n    Out[1] = b;\n    Out[2] = c;\n}\n",
    )
    .unwrap();
    let (code, _, err) = dxr_run(&["check", "--error-limit", "1", shader.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("cannot find `a`"), "{err}");
    assert!(!err.contains("cannot find `b`"), "{err}");
    assert!(
        err.contains("error: 2 more errors not shown (--error-limit 1); 3 in all"),
        "{err}"
    );
}

/// Diagnostics come out in translation order: an include that fails inside a header is
/// reported before the errors it causes in the file that included the header, even though the
/// header is another file; with `--error-limit 1` it is the only one shown.
#[test]
fn diagnostics_in_translation_order() {
    let dir = temp("translation-order");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("common.hlsli"),
        "#include \"missing_types.hlsli\"\nfloat Scale(float x) { return x * 2; }\n",
    )
    .unwrap();
    let main = dir.join("main.hlsl");
    std::fs::write(
        &main,
        "#include \"common.hlsli\"\nRWStructuredBuffer<float> Out;\n[numthreads(1, 1, 1)]\nvoid CS() {\n    MissingType m;\n    Out[0] = Scale(1);\n}\n",
    )
    .unwrap();
    let main = main.to_str().unwrap();
    let (code, _, err) = dxr_run(&["check", main]);
    assert_eq!(code, 1, "{err}");
    let include = err
        .find("error[E0014]")
        .expect("the failed include is reported");
    let unknown = err
        .find("error[E0201]")
        .expect("the unknown type is reported");
    assert!(include < unknown, "{err}");
    let (_, _, err) = dxr_run(&["check", "--error-limit", "1", main]);
    assert!(
        err.contains("error[E0014]") && !err.contains("error[E0201]"),
        "{err}"
    );
}

/// `--intersection` and `--bvh` (and `[scene] intersection`/`bvh` through `--set`) choose the
/// triangle test and BVH quality: the watertight default reports every crossing of the
/// stress case exactly once at every quality; the fast test cracks and double-hits.
#[test]
fn intersection_and_bvh_knobs() {
    let case = workspace().join("hlsl-tests/run/watertight-slanted-stress.hlsl");
    let counts = |extra: &[&str]| -> Vec<u32> {
        let out = temp("knob-counts.bin");
        let dump = format!("Out={}", out.display());
        let mut args = vec![
            "render",
            case.to_str().unwrap(),
            "--dispatch",
            "128x64x1",
            "--dump",
            &dump,
        ];
        args.extend_from_slice(extra);
        let (code, _, err) = dxr_run(&args);
        assert_eq!(code, 0, "{extra:?}: {err}");
        std::fs::read(&out)
            .unwrap()
            .chunks(4)
            .map(|w| u32::from_le_bytes(w.try_into().unwrap()))
            .collect()
    };
    for q in ["fast", "medium", "high"] {
        assert_eq!(counts(&["--bvh", q]), [16384, 0, 0], "--bvh {q}");
    }
    assert_eq!(counts(&["--intersection", "reference"]), [16384, 0, 0]);
    let fast = counts(&["--intersection", "fast"]);
    assert!(fast[1] + fast[2] > 0 && fast[0] < 16384, "{fast:?}");
    assert_eq!(counts(&["--set", "scene.intersection=\"fast\""]), fast);

    let (code, _, err) = dxr_run(&[
        "render",
        case.to_str().unwrap(),
        "--dispatch",
        "128x64x1",
        "--set",
        "scene.bvh=\"best\"",
    ]);
    assert_ne!(code, 0);
    assert!(
        err.contains("[scene] bvh = \"best\": expected \"fast\", \"medium\" or \"high\""),
        "{err}"
    );

    // The math mode is a run-file key too (its effect: tools/dxr-run/tests/render.rs).
    assert_eq!(counts(&["--math", "precise"]), [16384, 0, 0]);
    assert_eq!(counts(&["--math", "fast"]), [16384, 0, 0]);
    let (code, _, err) = dxr_run(&[
        "render",
        case.to_str().unwrap(),
        "--dispatch",
        "128x64x1",
        "--set",
        "math=\"quick\"",
    ]);
    assert_ne!(code, 0);
    assert!(
        err.contains("math = \"quick\": expected \"dxc\", \"precise\" or \"fast\""),
        "{err}"
    );
}

/// Outputs never destroy data: a golden image is never an output (`-o G --compare G`, or the
/// run file's `[output] file` at the golden: exit 2, the golden unchanged); image formats are
/// named by extension in any case and a wrong one fails before the run without touching an
/// existing file; files are staged and renamed into place only when every output was written
/// (a failing `--dump` leaves the image unwritten).
#[test]
fn outputs_never_destroy_data() {
    let golden = temp("golden.png");
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/pinhole",
        "-o",
        golden.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let original = std::fs::read(&golden).unwrap();

    let (code, _, err) = dxr_run(&[
        "render",
        "samples/pinhole",
        "-o",
        golden.to_str().unwrap(),
        "--compare",
        golden.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("is both the golden image of --compare and an output"),
        "{err}"
    );
    let set = format!("output.file={:?}", golden.display().to_string());
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/pinhole",
        "--set",
        &set,
        "--compare",
        golden.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(
        std::fs::read(&golden).unwrap(),
        original,
        "the golden is untouched"
    );
    // Comparing against it while writing elsewhere still works.
    let other = temp("other.png");
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/pinhole",
        "-o",
        other.to_str().unwrap(),
        "--compare",
        golden.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");

    let keep = temp("keep.jpg");
    std::fs::write(&keep, b"precious").unwrap();
    let (code, _, err) = dxr_run(&["render", "samples/pinhole", "-o", keep.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("`.jpg` is not an image format dxr-run writes"),
        "{err}"
    );
    assert!(err.contains(".png") && err.contains(".exr"), "{err}");
    assert_eq!(std::fs::read(&keep).unwrap(), b"precious");

    let exr = temp("keep.EXR");
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/pinhole",
        "-o",
        exr.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        &std::fs::read(&exr).unwrap()[..4],
        &[0x76, 0x2f, 0x31, 0x01],
        "OpenEXR magic"
    );

    let fresh = temp("fresh.png");
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/pinhole",
        "-o",
        fresh.to_str().unwrap(),
        "--dump",
        "NoSuchBuffer=x.bin",
    ]);
    assert_eq!(code, 3, "{err}");
    assert!(
        !fresh.exists(),
        "no output is renamed into place when the run fails"
    );
    let leftovers: Vec<_> = std::fs::read_dir(fresh.parent().unwrap())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(
        leftovers.is_empty(),
        "temporary files are removed: {leftovers:?}"
    );
}

/// Sizes that would abort the allocator are errors naming what asked for them, checked before
/// any allocation: a grid past DXR's 2^30 threads (the output texture used to be allocated
/// first), a run-file buffer count over the memory limit, an output texture over it; and
/// `--memory-limit` takes K/M/G sizes (a bad one is a usage error).
#[test]
fn absurd_sizes_are_errors_not_aborts() {
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/pinhole",
        "--width",
        "100000",
        "--height",
        "100000",
        "-o",
        temp("huge.png").to_str().unwrap(),
    ]);
    assert_eq!(code, 3, "{err}");
    assert!(
        err.contains("has 10000000000 threads; DXR allows at most 2^30"),
        "{err}"
    );

    let shader = temp("big-buffer.hlsl");
    std::fs::write(
        &shader,
        "/*@run\n[buffers.Big]\ncount = 4000000000\n*/\nRWStructuredBuffer<float4> Big;\n[numthreads(1, 1, 1)]\nvoid CS() { Big[0] = 1; }\n",
    )
    .unwrap();
    let (code, _, err) = dxr_run(&[
        "render",
        shader.to_str().unwrap(),
        "--dispatch",
        "1",
        "--memory-limit",
        "1G",
    ]);
    assert_eq!(code, 3, "{err}");
    assert!(
        err.contains("[buffers.Big] (count = 4000000000) needs 59.6 GiB (4000000000 × 16 bytes), over the memory limit of 1.0 GiB"),
        "{err}"
    );

    let (code, _, err) = dxr_run(&[
        "render",
        "samples/pinhole",
        "--width",
        "64",
        "--height",
        "64",
        "--memory-limit",
        "32K",
        "-o",
        temp("small.png").to_str().unwrap(),
    ]);
    assert_eq!(code, 3, "{err}");
    assert!(
        err.contains("the output texture `outTex` (64×64) needs 64.0 KiB"),
        "{err}"
    );
    let (code, _, _) = dxr_run(&[
        "render",
        "samples/pinhole",
        "--width",
        "64",
        "--height",
        "64",
        "--memory-limit",
        "1M",
        "-o",
        temp("small.png").to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0);
    let (code, _, err) = dxr_run(&["render", "samples/pinhole", "--memory-limit", "lots"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("`lots` is not a size"), "{err}");
}

/// Usage errors are exit 2 with a message: a worker count outside 1..=1024 (100000 threads
/// used to start, each with a 64 MiB stack); a `--printf-at`/`--trace` index outside the grid is
/// a warning that nothing is selected.
#[test]
fn usage_errors_and_index_warnings() {
    for n in ["0", "5000"] {
        let (code, _, err) = dxr_run(&["render", "samples/pinhole", "--threads", n]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("is not in 1..=1024"), "{err}");
    }
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/pinhole",
        "--width",
        "16",
        "--height",
        "16",
        "--printf-at",
        "5000,3",
        "-o",
        temp("warn.png").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: --printf-at 5000,3,0 is outside the 16×16×1 dispatch grid: nothing is selected"),
        "{err}"
    );
}

/// `check --help` says what its exit codes mean and how DXC's one-dash options are spelled;
/// a sample rendered without `-o` writes into the ignored `out/`, not into `samples/`.
#[test]
fn help_and_default_outputs_serve_newcomers() {
    let (code, out, _) = dxr_run(&["check", "--help"]);
    assert_eq!(code, 0);
    for s in [
        "Exit codes: 0 clean",
        "2 usage errors",
        "3 a file that cannot be read",
        "-HV 2021",
        "-WX",
    ] {
        assert!(out.contains(s), "`{s}` missing from:\n{out}");
    }
    let before: Vec<_> = std::fs::read_dir(workspace().join("samples/pinhole"))
        .unwrap()
        .collect();
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/pinhole",
        "--width",
        "8",
        "--height",
        "8",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let after: Vec<_> = std::fs::read_dir(workspace().join("samples/pinhole"))
        .unwrap()
        .collect();
    assert_eq!(before.len(), after.len(), "nothing new in samples/pinhole");
    assert!(workspace().join("out/pinhole.png").is_file());
}

/// Scene files: a malformed OBJ names its line (tobj names none); triangles no ray can hit
/// (NaN coordinates, collinear vertices) and a scene with nothing to hit are warned about
/// with counts instead of rendering silently as nothing.
#[test]
fn scene_file_errors_and_warnings() {
    let render = |obj: &str, text: &str| {
        let path = temp(obj);
        std::fs::write(&path, text).unwrap();
        let set = format!("scene.file={:?}", path.display().to_string());
        dxr_run(&[
            "render",
            "samples/lambert",
            "--set",
            &set,
            "--width",
            "8",
            "--height",
            "8",
            "-o",
            temp("scene.png").to_str().unwrap(),
        ])
    };
    let (code, _, err) = render("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 zz\nf 1 2 3\n");
    assert_eq!(code, 3, "{err}");
    assert!(
        err.contains("bad.obj: line 3: `v 0 1 zz`: a vertex needs 3 numbers"),
        "{err}"
    );
    let (code, _, err) = render("index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    assert_eq!(code, 3, "{err}");
    assert!(
        err.contains("line 4: `f 1 2 9`: `9` refers past the 3 vertices defined above it"),
        "{err}"
    );
    // A negative texture-coordinate reference past the start: tobj multiplied it before its
    // own check (an overflow panic in debug builds; found by the scene fuzzer).
    let (code, _, err) = render(
        "uv.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/-11 2/1 3/1\n",
    );
    assert_eq!(code, 3, "{err}");
    assert!(
        err.contains("line 5: `f 1/-11 2/1 3/1`: `1/-11` refers past the 1 texture coordinates"),
        "{err}"
    );
    let (code, _, err) = render(
        "nan.obj",
        "v 0 0 1\nv 1 0 1\nv nan 1 1\nv 0 1 1\nf 1 2 3\nf 1 2 4\nf 1 1 2\n",
    );
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains(
            "warning: scene: 1 triangle with a NaN or infinite coordinate (inactive: never hit)"
        ),
        "{err}"
    );
    assert!(
        err.contains("warning: scene: 1 degenerate triangle (collinear vertices: never hit)"),
        "{err}"
    );
    assert!(!err.contains("nothing a ray can hit"), "{err}");
    let (code, _, err) = render("flat.obj", "v 0 0 1\nv 1 0 1\nv 2 0 1\nf 1 2 3\n");
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: scene: nothing a ray can hit (every ray runs the miss shader)"),
        "{err}"
    );
}

/// `reflect` takes a run file or a sample folder like `check` and `render` do.
#[test]
fn reflect_takes_run_files_and_folders() {
    for p in ["samples/pinhole", "samples/lambert/dragon.toml"] {
        let (code, out, err) = dxr_run(&["reflect", p]);
        assert_eq!(code, 0, "{p}: {err}");
        assert!(
            out.contains("\"entry_points\"") && out.contains("\"bindings\""),
            "{out}"
        );
    }
}

/// `--buffer` counts past 32 bits are usage errors naming the range; `--set camera.*` on a run
/// without a camera starts from the default camera (it failed with "missing field `position`").
#[test]
fn buffer_counts_and_camera_sets() {
    let (code, _, err) = dxr_run(&[
        "render",
        "hlsl-tests/run/printf.hlsl",
        "--dispatch",
        "1",
        "--buffer",
        "Out=99999999999",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("the count must be a whole number from 0 to 4294967295"),
        "{err}"
    );
    let (code, _, err) = dxr_run(&[
        "render",
        "hlsl-tests/run/printf.hlsl",
        "--dispatch",
        "2x2",
        "--set",
        "camera.vfov=20",
    ]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn traversal_visitor_renders_the_same_image_and_timings_count_the_paths() {
    let auto = temp("auto.png");
    let args = ["--width", "24", "--height", "16"];
    let mut a = vec![
        "render",
        "samples/pinhole",
        "-o",
        auto.to_str().unwrap(),
        "--timings",
    ];
    a.extend(args);
    let (code, _, err) = dxr_run(&a);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("traversal: 384 of 384 rays on the opaque-triangle path"),
        "{err}"
    );
    // Every ray on the general visitor: the same image, byte for byte.
    let visitor = temp("visitor.png");
    let mut b = vec![
        "render",
        "samples/pinhole",
        "-o",
        visitor.to_str().unwrap(),
        "--timings",
        "--traversal",
        "visitor",
    ];
    b.extend(args);
    let (code, _, err) = dxr_run(&b);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("traversal: 0 of 384 rays on the opaque-triangle path"),
        "{err}"
    );
    assert_eq!(
        std::fs::read(&auto).unwrap(),
        std::fs::read(&visitor).unwrap()
    );
    let (code, _, err) = dxr_run(&["render", "samples/pinhole", "--traversal", "fast"]);
    assert_eq!(code, 2, "{err}");
}

/// `--timings` splits the BVH build into its stages, each timed inside the build, so together
/// they are at most the whole `bvh` time.
#[test]
fn timings_split_the_bvh_build_into_its_stages() {
    let out = temp("stages.png");
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/pinhole",
        "-o",
        out.to_str().unwrap(),
        "--timings",
        "--width",
        "8",
        "--height",
        "8",
    ]);
    assert_eq!(code, 0, "{err}");
    let ms_after = |line: &str, name: &str| -> f64 {
        let at = line
            .find(&format!("{name} "))
            .unwrap_or_else(|| panic!("{name}: {line}"));
        let rest = &line[at + name.len() + 1..];
        rest[..rest.find(" ms").unwrap()].parse().unwrap()
    };
    let total_line = err.lines().find(|l| l.starts_with("timings:")).expect(&err);
    let total = ms_after(total_line, "bvh");
    let stages = err
        .lines()
        .find(|l| l.starts_with("bvh build:"))
        .expect(&err);
    let names = [
        "prepare",
        "ploc",
        "reinsertion",
        "wide nodes",
        "leaf triangles",
    ];
    let times: Vec<f64> = names.iter().map(|n| ms_after(stages, n)).collect();
    assert!(times.iter().all(|&t| t >= 0.0), "{stages}");
    // Each figure is rounded to 0.01 ms.
    assert!(
        times.iter().sum::<f64>() <= total + 0.05,
        "{stages} / {total_line}"
    );
}

/// `check -T` knows shader model 6.9: SER code checks clean with `lib_6_9` (and with no
/// target), and an older target gets one error naming the model it needs; before 6.9 the
/// name `HitObject` is free for a file's own struct, as in DXC.
#[test]
fn check_names_the_shader_model_ser_needs() {
    let ser = temp("ser-sm.hlsl");
    std::fs::write(
        &ser,
        "[shader(\"raygeneration\")]\nvoid RG() {\n    dx::HitObject h = dx::HitObject::MakeNop();\n    dx::MaybeReorderThread(h);\n}\n",
    )
    .unwrap();
    let ser = ser.to_str().unwrap();
    for ok in [&["check", "-T", "lib_6_9", ser][..], &["check", ser]] {
        let (code, _, err) = dxr_run(ok);
        assert_eq!(code, 0, "{err}");
    }
    let (code, _, err) = dxr_run(&["check", "-T", "lib_6_8", ser]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains(
            "`dx::HitObject` needs shader model 6.9 (`-T lib_6_9`); the target is shader model 6.8"
        ),
        "{err}"
    );
    assert_eq!(err.matches("error[E0258]").count(), 1, "{err}");
    let omm = temp("omm-sm.hlsl");
    std::fs::write(
        &omm,
        "RaytracingAccelerationStructure s;\nRWStructuredBuffer<uint> Out;\n[shader(\"raygeneration\")]\nvoid RG() {\n    RayDesc r = (RayDesc)0;\n    RayQuery<RAY_FLAG_NONE, RAYQUERY_FLAG_ALLOW_OPACITY_MICROMAPS> q;\n    q.TraceRayInline(s, RAY_FLAG_FORCE_OMM_2_STATE, 0xFF, r);\n    Out[0] = q.Proceed();\n}\n",
    )
    .unwrap();
    let (code, _, err) = dxr_run(&["check", "-T", "lib_6_9", omm.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = dxr_run(&["check", "-T", "lib_6_6", omm.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("`RAYQUERY_FLAG_ALLOW_OPACITY_MICROMAPS` needs shader model 6.9"),
        "{err}"
    );
    let own = temp("own-hitobject.hlsl");
    std::fs::write(
        &own,
        "struct HitObject { uint v; };\nRWStructuredBuffer<uint> Out;\n[shader(\"raygeneration\")]\nvoid RG() { HitObject h = { 3 }; Out[0] = h.v; }\n",
    )
    .unwrap();
    for target in ["lib_6_8", "lib_6_9"] {
        let (code, _, err) = dxr_run(&["check", "-T", target, own.to_str().unwrap()]);
        assert_eq!(code, 0, "{target}: {err}");
    }
}

/// A run file's opacity micromaps are checked when the scene is built: a state count that is
/// not 4^level, a state the format does not have, an index past the array, a format other
/// than 2 or 4 states, each an error naming the geometry and the map.
#[test]
fn bad_opacity_micromaps_are_run_file_errors() {
    let shader = temp("omm.hlsl");
    std::fs::write(
        &shader,
        "RaytracingAccelerationStructure scene;\nRWStructuredBuffer<uint> Out;\nstruct P { uint v; };\n[shader(\"raygeneration\")] void RG() { RayDesc r = { float3(0, 0, 0), 0, float3(0, 0, 1), 10 }; P p = { 0 }; TraceRay(scene, 0, 0xFF, 0, 1, 0, r, p); Out[0] = p.v; }\n[shader(\"miss\")] void M(inout P p) { p.v = 1; }\n",
    )
    .unwrap();
    for (omm, want) in [
        (
            "{ maps = [{ format = 4, level = 1, states = [0, 1, 2] }] }",
            "map 0: a level-1 micromap has 4 micro-triangles, but 3 states are given",
        ),
        (
            "{ maps = [{ format = 2, level = 0, states = [3] }] }",
            "map 0: micro-triangle 0: state 3 is not a 2-state value (0 to 1)",
        ),
        (
            "{ maps = [{ format = 2, level = 0, states = [1] }], indices = [1] }",
            "triangle 0: micromap 1 is past the array's 1 entries",
        ),
        (
            "{ maps = [{ format = 3, level = 0, states = [1] }] }",
            "map 0: format 3: give 2 or 4 (states)",
        ),
    ] {
        let run = temp("omm.toml");
        std::fs::write(
            &run,
            format!(
                "shader = \"omm.hlsl\"\n[pipeline]\nflags = [\"allow_opacity_micromaps\"]\n[[scene.blas]]\nname = \"t\"\n[[scene.blas.geometry]]\npositions = [[-1.0, -1.0, 5.0], [1.0, -1.0, 5.0], [-1.0, 1.0, 5.0]]\nindices = [[0, 1, 2]]\nomm = {omm}\n[[scene.instance]]\nblas = \"t\"\n"
            ),
        )
        .unwrap();
        let (code, _, err) = dxr_run(&["render", run.to_str().unwrap(), "--dispatch", "1x1x1"]);
        assert_ne!(code, 0, "{omm}: {err}");
        assert!(
            err.contains("geometry") && err.contains(want),
            "{omm}: {err}"
        );
    }
}

/// `--timings` reports what opacity micromaps saved and how many threads reordering sorted,
/// and `--no-reorder` turns reordering off.
#[test]
fn timings_report_micromaps_and_reordering() {
    let (code, _, err) = dxr_run(&[
        "render",
        "hlsl-tests/run/omm-four-state.hlsl",
        "--dispatch",
        "4x4x1",
        "--buffer",
        "Out=32",
        "--timings",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("opacity micromaps: 10 triangle candidates decided without an any-hit shader, 10 any-hit invocations saved"),
        "{err}"
    );
    let reorder = |extra: &[&str]| {
        let mut args = vec![
            "render",
            "hlsl-tests/run/ser-reorder-order.hlsl",
            "--dispatch",
            "8x1x1",
            "--buffer",
            "Slot=8",
            "--buffer",
            "Shader=8",
            "--buffer",
            "Counter=1",
            "--timings",
        ];
        args.extend(extra);
        let (code, _, err) = dxr_run(&args);
        assert_eq!(code, 0, "{err}");
        err
    };
    assert!(reorder(&[]).contains("reordering: 8 MaybeReorderThread calls sorted their thread"));
    assert!(!reorder(&["--no-reorder"]).contains("reordering:"));
}

/// `--timings` reports the rays walked in packets (where the CPU has AVX2), and
/// `--no-packets` traces one ray at a time with the same image.
#[test]
fn timings_report_packets_and_no_packets_changes_nothing() {
    let run = |extra: &[&str]| {
        let out = temp(&format!("packets{}.png", extra.len()));
        let mut args = vec![
            "render",
            "samples/pinhole/pinhole.hlsl",
            "--width",
            "64",
            "--height",
            "32",
            "--timings",
            "-o",
            out.to_str().unwrap(),
        ];
        args.extend(extra);
        let (code, _, err) = dxr_run(&args);
        assert_eq!(code, 0, "{err}");
        (err, std::fs::read(&out).unwrap())
    };
    let (with, image) = run(&[]);
    let (without, single) = run(&["--no-packets"]);
    assert!(image == single, "packets changed the image");
    assert!(!without.contains("packets:"), "{without}");
    if std::is_x86_feature_detected!("avx2") {
        assert!(with.contains("rays walked in 8-ray packets"), "{with}");
    }
}

#[test]
fn ir_prints_the_jit_output_with_clif_and_asm() {
    let (code, ir, err) = dxr_run(&["ir", "samples/lambert/lambert.hlsl"]);
    assert_eq!(code, 0, "{err}");
    assert!(ir.contains("entry closesthit Shade = fn1"), "{ir}");
    let (code, clif, err) = dxr_run(&["ir", "--clif", "samples/lambert/lambert.hlsl"]);
    assert_eq!(code, 0, "{err}");
    // One Cranelift function per entry, each headed by its name.
    for entry in ["; entry RayGen", "; entry Shade", "; entry Sky"] {
        assert!(clif.contains(entry), "missing `{entry}` in:\n{clif}");
    }
    assert!(
        clif.contains("function ") && clif.contains("return"),
        "{clif}"
    );
    let (code, asm, err) = dxr_run(&["ir", "--asm", "samples/lambert/lambert.hlsl"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(asm.matches("; entry ").count(), 3, "{asm}");
    // x86-64 or AArch64 machine code, not IR: every function ends in a return instruction.
    assert!(asm.contains("ret"), "{asm}");
    assert!(!asm.contains("function "), "{asm}");
    // A shader that does not compile prints its diagnostics, exit code 1.
    let (code, _, err) = dxr_run(&["ir", "--asm", "hlsl-tests/sema/slide-verbatim.hlsl"]);
    assert_eq!(code, 1);
    assert!(err.contains("error["), "{err}");
}

/// TraceRay flags known only at run time are checked per ray: a pair DXR calls invalid and an
/// undefined bit alone each count once (the warning), single valid flags and none do not.
#[test]
fn invalid_ray_flag_combinations_are_counted_per_ray() {
    let dir = temp("invalid-flags");
    std::fs::create_dir_all(&dir).unwrap();
    let shader = dir.join("flags.hlsl");
    std::fs::write(
        &shader,
        r#"
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure scene;
struct P { float3 c; };
[shader("raygeneration")]
void Gen() {
    uint i = DispatchRaysIndex().x;
    // One ray per pixel: no flag, a cull pair, an undefined bit, FORCE_OPAQUE, FORCE_OPAQUE
    // with ACCEPT_FIRST_HIT_AND_END_SEARCH, FORCE_OPAQUE with CULL_OPAQUE.
    uint flags[6] = { 0, 0x30, 0x800, 0x1, 0x5, 0x41 };
    RayDesc r;
    r.Origin = float3(0, 0, -5);
    r.Direction = float3(0, 0, 1);
    r.TMin = 0;
    r.TMax = 100;
    P p = { float3(0, 0, 0) };
    TraceRay(scene, flags[i], 0xFF, 0, 1, 0, r, p);
    outTex[DispatchRaysIndex().xy] = float4(p.c, 1);
}
[shader("closesthit")]
void Hit(inout P p, BuiltInTriangleIntersectionAttributes a) { p.c = float3(1, 0, 0); }
[shader("miss")]
void Miss(inout P p) { p.c = float3(0, 0, 1); }
"#,
    )
    .unwrap();
    let out = dir.join("flags.png");
    let (code, _, err) = dxr_run(&[
        "render",
        shader.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--width",
        "6",
        "--height",
        "1",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: 3 TraceRay calls used an invalid ray-flag combination"),
        "{err}"
    );
}
