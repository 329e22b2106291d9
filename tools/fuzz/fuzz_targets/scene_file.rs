//! Scene files: the first byte picks the format (OBJ, PLY, glTF JSON, GLB), the rest is the
//! file; it is loaded the way a run file's `[scene] file` is, and a triangle mesh is built
//! into a BVH and hit by one ray. Errors are values; only panics, hangs and aborts are found.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::io::Write;

fuzz_target!(|data: &[u8]| {
    let Some((&kind, body)) = data.split_first() else { return };
    let ext = ["obj", "ply", "gltf", "glb", "obj.gz"][kind as usize % 5];
    // One file per process, rewritten per input (the loaders read paths, as run files give).
    let dir = std::env::temp_dir().join(format!("dxr-fuzz-scene-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let path = dir.join(format!("input.{ext}"));
    let Ok(mut f) = std::fs::File::create(&path) else { return };
    if f.write_all(body).is_err() {
        return;
    }
    drop(f);
    let options = dxr_scene::BuildOptions::default();
    if ext.starts_with("gl") {
        if let Ok((instances, _)) = dxr_driver::mesh::load_gltf(&path, &options) {
            let _ = dxr_scene::Tlas::build(instances);
        }
    } else if let Ok((mesh, _)) = dxr_driver::mesh::load_full(&path) {
        if let Ok(blas) = dxr_scene::TriangleBlas::build(&mesh) {
            let _ = blas.unhittable();
        }
    }
});
