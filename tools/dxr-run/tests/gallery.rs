//! The gallery (`samples/gallery.toml`): every sample renders from its run file through the CLI
//! and matches its golden image, at 1 and 2 threads with the same bytes.

use std::path::{Path, PathBuf};
use std::process::Command;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dxr-run-gallery-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn dxr_run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_dxr-run"))
        .args(args)
        .current_dir(workspace())
        .output()
        .expect("dxr-run runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

struct Sample {
    path: String,
    ci: Vec<String>,
}

fn gallery() -> Vec<Sample> {
    let text = std::fs::read_to_string(workspace().join("samples/gallery.toml")).unwrap();
    let doc: toml::Table = text.parse().expect("gallery.toml parses");
    doc["sample"]
        .as_array()
        .expect("[[sample]] entries")
        .iter()
        .map(|s| Sample {
            path: s["path"].as_str().unwrap().to_string(),
            ci: s["ci"]
                .as_array()
                .unwrap()
                .iter()
                .map(|a| a.as_str().unwrap().to_string())
                .collect(),
        })
        .collect()
}

/// Each sample matches its golden (one 8-bit step of slack, for a libm that rounds a
/// transcendental differently), and its renders at 1 and 2 threads are the same bytes.
#[test]
fn every_sample_matches_its_golden_at_any_thread_count() {
    let samples = gallery();
    assert!(samples.len() >= 7, "the gallery lists its samples");
    for s in &samples {
        let golden = format!("{}/golden.png", s.path);
        assert!(workspace().join(&golden).is_file(), "{golden} is missing");
        let mut outputs = Vec::new();
        for threads in ["1", "2"] {
            let name = s.path.replace('/', "-");
            let out = temp(&format!("{name}-{threads}.png"));
            let mut args: Vec<&str> = vec!["render", &s.path];
            args.extend(s.ci.iter().map(String::as_str));
            args.extend([
                "--threads",
                threads,
                "-o",
                out.to_str().unwrap(),
                "--compare",
                &golden,
                "--tolerance",
                "1",
            ]);
            let (code, stdout, err) = dxr_run(&args);
            assert_eq!(code, 0, "{} at {threads} threads:\n{stdout}\n{err}", s.path);
            outputs.push(std::fs::read(&out).unwrap());
        }
        assert!(
            outputs[0] == outputs[1],
            "{}: 1 and 2 threads differ",
            s.path
        );
    }
}

/// Every golden image in `samples/` belongs to a gallery entry (none is left unchecked).
#[test]
fn every_golden_is_in_the_gallery() {
    let listed: Vec<String> = gallery().into_iter().map(|s| s.path).collect();
    for entry in std::fs::read_dir(workspace().join("samples")).unwrap() {
        let dir = entry.unwrap().path();
        if dir.join("golden.png").is_file() {
            let name = format!("samples/{}", dir.file_name().unwrap().to_str().unwrap());
            assert!(
                listed.contains(&name),
                "{name}/golden.png is not in gallery.toml"
            );
        }
    }
}

/// The mirror sample needs the recursion depth it declares: camera ray, reflection, then the
/// reflected ground point's shadow ray is depth 3, which a pipeline of depth 2 refuses.
#[test]
fn the_mirror_sample_needs_its_recursion_depth() {
    let out = temp("mirror-depth.png");
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/mirror",
        "--width",
        "48",
        "--height",
        "32",
        "--set",
        "pipeline.max_recursion_depth=2",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 4, "{err}");
    assert!(
        err.contains("exceeds the pipeline's MaxTraceRecursionDepth of 2"),
        "{err}"
    );
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/mirror",
        "--width",
        "48",
        "--height",
        "32",
        "--set",
        "pipeline.max_recursion_depth=3",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
}
