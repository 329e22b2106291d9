//! Runs every `.hlsl` case under `hlsl-tests/` through the public compiler and run paths.
//! Each folder is one test; a failure lists every failing file with what went wrong.

use hlsl_tests::{collect, parse_test, run_check, run_ir, run_render, Kind};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

fn run_folder(folder: &str) {
    let mut files = collect(&root().join(folder));
    assert!(!files.is_empty(), "no cases in hlsl-tests/{folder}");
    // `HLSL_CASE=text`: only the cases whose path contains it (for working on one case).
    if let Ok(only) = std::env::var("HLSL_CASE") {
        files.retain(|f| f.to_string_lossy().contains(&only));
    }
    let mut failures = Vec::new();
    for f in &files {
        let rel = f.strip_prefix(root()).unwrap_or(f).display().to_string();
        let text = std::fs::read_to_string(f).expect("readable test file");
        let t = match parse_test(Path::new(&rel), &text) {
            Ok(t) => t,
            Err(e) => {
                failures.push(format!("{rel}: {e}"));
                continue;
            }
        };
        let t = hlsl_tests::TestFile {
            path: f.clone(),
            ..t
        };
        let problems = match t.kind {
            Kind::Check => run_check(&t),
            Kind::Run => run_render(&t),
            Kind::Ir => match run_ir(&t) {
                Ok(ir) => {
                    let name = f.file_stem().unwrap().to_string_lossy().to_string();
                    let mut settings = insta::Settings::clone_current();
                    settings.set_snapshot_path(root().join("snapshots"));
                    settings.set_prepend_module_to_snapshot(false);
                    settings.set_description(format!("IR of hlsl-tests/{rel}"));
                    settings.bind(|| insta::assert_snapshot!(name, ir));
                    Vec::new()
                }
                Err(p) => p,
            },
        };
        if problems.is_empty() {
            println!("ok   {rel}");
        } else {
            println!("FAIL {rel}");
            failures.push(format!("{rel}:\n  {}", problems.join("\n  ")));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        files.len(),
        failures.join("\n")
    );
}

#[test]
fn syntax() {
    run_folder("syntax");
}

#[test]
fn sema() {
    run_folder("sema");
}

#[test]
fn ir() {
    run_folder("ir");
}

#[test]
fn run() {
    run_folder("run");
}

#[test]
fn stage() {
    run_folder("stage");
}

/// The stage cases are generated from the table; this keeps them from drifting apart.
#[test]
fn stage_cases_cover_every_unavailable_cell() {
    let mut missing = Vec::new();
    let mut cells = 0;
    for i in dxr_abi::INTRINSICS {
        if i.kind == dxr_abi::IntrinsicKind::RayQuery {
            continue;
        }
        for s in dxr_abi::Stage::ALL {
            if !i.stages.contains(s) {
                cells += 1;
                // `dx::HitObject::TraceRay` is in `HitObject.TraceRay-in-….hlsl`.
                let file = i.name.trim_start_matches("dx::").replace("::", ".");
                let f = root().join(format!("stage/{file}-in-{s}.hlsl"));
                if !f.is_file() {
                    missing.push(f.display().to_string());
                }
            }
        }
    }
    assert!(missing.is_empty(), "missing stage cases: {missing:?}");
    let files = collect(&root().join("stage")).len();
    assert_eq!(
        files,
        cells + 1,
        "one case per unavailable cell plus all-allowed.hlsl"
    );
}
