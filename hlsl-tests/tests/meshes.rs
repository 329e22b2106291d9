//! The real meshes in `../shared/data/meshes/` load and render with the Lambert sample. They are
//! not part of the project: each test skips, saying why, when its file is absent.

use std::path::{Path, PathBuf};

fn shared_mesh(name: &str) -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/data/meshes")
        .join(name);
    if p.is_file() {
        Some(p)
    } else {
        println!(
            "skipped: {} is not there (the shared test data sits beside the project)",
            p.display()
        );
        None
    }
}

/// Renders the Lambert sample with another mesh at 48×48 and returns (lit pixels, mesh size).
fn render(mesh: &Path) -> (usize, usize) {
    let sample = Path::new(env!("CARGO_MANIFEST_DIR")).join("../samples/lambert");
    let mut run = dxr_driver::load(&sample).expect("the sample loads");
    run.apply_sets(&[format!("scene.file={:?}", mesh.display().to_string())])
        .unwrap();
    let triangles = dxr_driver::scene_mesh(&run).unwrap().indices.len();
    let r = dxr_driver::render(
        &run,
        &dxr_driver::RenderOptions {
            width: Some(48),
            height: Some(48),
            ..Default::default()
        },
    )
    .expect("renders");
    let image = r.image.expect("an output texture");
    let sky = [0.05, 0.06, 0.09, 1.0];
    let mut lit = 0;
    for y in 0..48 {
        for x in 0..48 {
            let c = image.texel_f32(x, y);
            if c != sky {
                lit += 1;
                // Lambert with ambient 0.15 of an albedo of at most 0.85: within [0.15·a, a].
                assert!(
                    c[0] >= 0.85 * 0.15 - 1e-5 && c[0] <= 0.85 + 1e-5,
                    "pixel ({x},{y}) = {c:?}"
                );
            }
        }
    }
    (lit, triangles)
}

#[test]
fn bunny_obj() {
    let Some(m) = shared_mesh("stanford-bunny.obj") else {
        return;
    };
    let (lit, tris) = render(&m);
    assert_eq!(tris, 69_451, "triangle count of the bunny");
    assert!(
        lit > 48 * 48 / 5,
        "the auto-framed bunny covers a good part of the view ({lit} px)"
    );
}

#[test]
fn dragon_ply_gz() {
    let Some(m) = shared_mesh("dragon_vrip.ply.gz") else {
        return;
    };
    let (lit, tris) = render(&m);
    assert!(tris >= 871_000, "{tris} triangles");
    assert!(lit > 48 * 48 / 6, "{lit} px");
}

#[test]
fn kitchen_obj_loads() {
    let Some(m) = shared_mesh("kitchen.obj") else {
        return;
    };
    let mesh = dxr_driver::mesh::load(&m).expect("loads");
    assert!(
        mesh.indices.len() >= 56_939,
        "{} triangles",
        mesh.indices.len()
    );
    let accel = dxr_runtime::AccelerationStructure::from_mesh(&mesh).expect("builds");
    assert!(accel.tlas().bounds().is_some());
}

/// The Lambert sample's `spp` knob (`[cbuffer] spp`): at 1 ray per pixel every pixel is the sky
/// or one shaded face; more rays average sub-pixel samples, so silhouette pixels blend the two,
/// and the image converges (closer to a 64-ray reference at 16 rays than at 1). The mesh is an
/// icosphere written here as OBJ, so the test needs no shared data.
#[test]
fn lambert_samples_per_pixel() {
    let mesh = dxr_scene::stress::icosphere(3, 1.0, [0.0; 3]);
    let dir = std::env::temp_dir().join(format!("dxr-spp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let obj = dir.join("sphere.obj");
    let mut text = String::new();
    for p in &mesh.positions {
        text += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    for t in &mesh.indices {
        text += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    std::fs::write(&obj, text).unwrap();
    let sample = Path::new(env!("CARGO_MANIFEST_DIR")).join("../samples/lambert");
    let image = |spp: u32| -> Vec<[f32; 4]> {
        let mut run = dxr_driver::load(&sample).expect("the sample loads");
        run.apply_sets(&[
            format!("scene.file={:?}", obj.display().to_string()),
            format!("cbuffer.spp={spp}"),
        ])
        .unwrap();
        let r = dxr_driver::render(
            &run,
            &dxr_driver::RenderOptions {
                width: Some(40),
                height: Some(40),
                ..Default::default()
            },
        )
        .expect("renders");
        let img = r.image.expect("an output texture");
        (0..40 * 40)
            .map(|i| {
                let c = img.texel_f32(i % 40, i / 40);
                [c[0], c[1], c[2], c[3]]
            })
            .collect()
    };
    let sky = [0.05f32, 0.06, 0.09, 1.0];
    // Below the darkest shade (ambient 0.15 of albedo 0.85) and not the sky: a blend.
    let blends = |img: &[[f32; 4]]| {
        img.iter()
            .filter(|c| **c != sky && c[0] < 0.85 * 0.15 - 1e-4)
            .count()
    };
    let (one, sixteen, reference) = (image(1), image(16), image(64));
    assert_eq!(blends(&one), 0);
    assert!(
        blends(&sixteen) > 10,
        "{} silhouette blends",
        blends(&sixteen)
    );
    let rmse = |a: &[[f32; 4]]| {
        let se: f64 = a
            .iter()
            .zip(&reference)
            .map(|(p, q)| (0..3).map(|k| ((p[k] - q[k]) as f64).powi(2)).sum::<f64>())
            .sum();
        (se / (3 * a.len()) as f64).sqrt()
    };
    assert!(
        rmse(&sixteen) < 0.5 * rmse(&one),
        "{} vs {}",
        rmse(&sixteen),
        rmse(&one)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
