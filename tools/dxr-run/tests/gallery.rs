//! Pictures through the CLI: the gallery (`samples/gallery.toml`: every sample renders from its
//! run file and matches its golden image, at 1 and 2 threads with the same bytes) and heatmaps
//! (`--heatmap`; their exact values are checked by the `expect-heat` run cases).

mod common;
use common::{dxr_run, scratch, workspace};

use std::path::PathBuf;

fn temp(name: &str) -> PathBuf {
    scratch("dxr-run-gallery", name)
}

struct Sample {
    path: String,
    /// `golden`, else `path/golden.png`.
    golden: String,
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
            golden: s.get("golden").map_or_else(
                || format!("{}/golden.png", s["path"].as_str().unwrap()),
                |g| g.as_str().unwrap().to_string(),
            ),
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
/// transcendental differently), and its renders at 1 and 2 threads, and one ray at a time
/// (`--no-packets`), are the same bytes.
#[test]
fn every_sample_matches_its_golden_at_any_thread_count() {
    let samples = gallery();
    assert!(samples.len() >= 7, "the gallery lists its samples");
    for s in &samples {
        let golden = s.golden.clone();
        assert!(workspace().join(&golden).is_file(), "{golden} is missing");
        let mut outputs = Vec::new();
        for (threads, extra) in [("1", None), ("2", None), ("1", Some("--no-packets"))] {
            let name = s.path.replace('/', "-");
            let out = temp(&format!("{name}-{threads}{}.png", extra.unwrap_or("")));
            let mut args: Vec<&str> = vec!["render", &s.path];
            args.extend(s.ci.iter().map(String::as_str));
            args.extend(extra);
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
        assert!(
            outputs[0] == outputs[2],
            "{}: packets and one ray at a time differ",
            s.path
        );
    }
}

/// The path tracer with shader execution reordering (`ser.toml`: HitObject::TraceRay,
/// MaybeReorderThread by material, Invoke) renders the same bytes as with TraceRay, with and
/// without reordering.
#[test]
fn the_ser_path_tracer_is_the_path_tracer_byte_for_byte() {
    let mut images = Vec::new();
    for (name, args) in [
        ("plain", &["samples/pathtracer"][..]),
        ("ser", &["samples/pathtracer/ser.toml"]),
        (
            "ser-no-reorder",
            &["samples/pathtracer/ser.toml", "--no-reorder"],
        ),
    ] {
        let out = temp(&format!("pathtracer-{name}.png"));
        let mut a: Vec<&str> = vec!["render"];
        a.extend(args);
        a.extend([
            "--width",
            "64",
            "--height",
            "64",
            "--set",
            "cbuffer.spp=4",
            "--timings",
        ]);
        a.extend(["-o", out.to_str().unwrap()]);
        let (code, _, err) = dxr_run(&a);
        assert_eq!(code, 0, "{name}: {err}");
        assert_eq!(
            err.contains("MaybeReorderThread calls sorted their thread"),
            name == "ser",
            "{name}: {err}"
        );
        images.push(std::fs::read(&out).unwrap());
    }
    assert!(images[0] == images[1], "SER differs from TraceRay");
    assert!(images[1] == images[2], "reordering changed the image");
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

/// `--heatmap KIND` writes the heatmap instead of the render, as a PNG with the colour bar
/// underneath (its ends the scale's ends), prints the range, and refuses EXR and `--compare`.
#[test]
fn heatmap_writes_a_png_with_its_scale_and_range() {
    let out = temp("heat.png");
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/procedural",
        "--width",
        "48",
        "--height",
        "32",
        "--heatmap",
        "anyhit",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("heatmap anyhit: min 0, max 1 any-hit invocations per pixel"),
        "{err}"
    );
    let img = image::open(&out).unwrap().to_rgba8();
    assert_eq!(img.width(), 48);
    assert!(img.height() > 32, "the legend is under the image");
    // The bar's first row, two pixels under the image: dark blue at 0, yellow at the end.
    assert_eq!(img.get_pixel(0, 34).0, [68, 1, 84, 255]);
    assert_eq!(img.get_pixel(47, 34).0, [253, 231, 37, 255]);
    // The sky: no any-hit.
    assert_eq!(img.get_pixel(0, 0).0, [68, 1, 84, 255]);
    let exr = temp("heat.exr");
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/procedural",
        "--heatmap",
        "nodes",
        "-o",
        exr.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--heatmap writes a PNG"), "{err}");
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/procedural",
        "--heatmap",
        "nodes",
        "--compare",
        "samples/procedural/golden.png",
    ]);
    assert_eq!(code, 2, "{err}");
}

/// The time heatmap measures each thread's launch shader: a thread that loops for millions of
/// iterations takes longer than one that returns at once.
#[test]
fn heatmap_time_follows_the_work_per_pixel() {
    let src = temp("busy.hlsl");
    std::fs::write(
        &src,
        "RWStructuredBuffer<float> Out;\n\
         [shader(\"raygeneration\")]\n\
         void RG() {\n\
             uint x = DispatchRaysIndex().x;\n\
             float a = 1;\n\
             for (uint i = 0; i < (x == 1 ? 5000000u : 0u); i++) a = a * 0.999 + 1;\n\
             Out[x] = a;\n\
         }\n",
    )
    .unwrap();
    let out = temp("busy.png");
    let (code, _, err) = dxr_run(&[
        "render",
        src.to_str().unwrap(),
        "--dispatch",
        "2x1",
        "--heatmap",
        "time",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let img = image::open(&out).unwrap().to_rgba8();
    // Pixel 1 holds the maximum (yellow), pixel 0 the minimum (dark blue).
    assert_eq!(img.get_pixel(0, 0).0, [68, 1, 84, 255], "{err}");
    assert_eq!(img.get_pixel(1, 0).0, [253, 231, 37, 255], "{err}");
}

/// `--trace X,Y --trace-image` draws that pixel's ray tree over the render: on the mirror
/// sphere, the camera ray, the reflection (yellow) and the shadow ray of the ground point it
/// reaches (cyan).
#[test]
fn trace_image_draws_the_ray_tree_of_a_mirror_pixel() {
    let out = temp("tree-render.png");
    let tree = temp("tree.png");
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/mirror",
        "--width",
        "192",
        "--height",
        "128",
        "--trace",
        "87,80",
        "--printf-limit",
        "0",
        "--trace-image",
        tree.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("ray tree of pixel (87, 80): 3 TraceRay calls"),
        "{err}"
    );
    let img = image::open(&tree).unwrap().to_rgba8();
    let count = |c: [u8; 4]| img.pixels().filter(|p| p.0 == c).count();
    assert!(count([255, 220, 0, 255]) > 5, "the reflection ray is drawn");
    assert!(count([0, 230, 255, 255]) > 5, "the shadow ray is drawn");
    assert_eq!(
        img.get_pixel(87, 77).0,
        [0, 255, 0, 255],
        "the traced pixel's cross"
    );
    // The render itself is written unchanged.
    let render = image::open(&out).unwrap().to_rgba8();
    let golden = image::open(workspace().join("samples/mirror/golden.png"))
        .unwrap()
        .to_rgba8();
    assert!(render == golden);
    let (code, _, err) = dxr_run(&[
        "render",
        "samples/mirror",
        "--trace-image",
        tree.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "--trace-image needs --trace: {err}");
}

/// The README's pictures of what the pipeline did are what these commands make today.
#[test]
fn the_readme_heatmap_and_ray_tree_are_current() {
    for (args, picture) in [
        (
            vec![
                "render",
                "samples/instancing",
                "--width",
                "192",
                "--height",
                "128",
                "--heatmap",
                "nodes",
            ],
            "samples/instancing/heatmap-nodes.png",
        ),
        (
            vec![
                "render",
                "samples/mirror",
                "--width",
                "192",
                "--height",
                "128",
                "--trace",
                "87,80",
                "--printf-limit",
                "0",
                "--trace-image",
                "TREE",
            ],
            "samples/mirror/ray-tree.png",
        ),
    ] {
        let out = temp(&picture.replace('/', "-"));
        let render = temp("readme-render.png");
        let mut a: Vec<&str> = args
            .iter()
            .map(|s| {
                if *s == "TREE" {
                    out.to_str().unwrap()
                } else {
                    s
                }
            })
            .collect();
        if picture.ends_with("ray-tree.png") {
            a.extend(["-o", render.to_str().unwrap()]);
        } else {
            a.extend(["-o", out.to_str().unwrap()]);
        }
        let (code, _, err) = dxr_run(&a);
        assert_eq!(code, 0, "{err}");
        let got = image::open(&out).unwrap().to_rgba8();
        let want = image::open(workspace().join(picture)).unwrap().to_rgba8();
        assert!(got == want, "{picture} is out of date: {}", a.join(" "));
    }
}
