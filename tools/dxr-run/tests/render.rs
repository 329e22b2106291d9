//! Rendering through the library path that `dxr-run render` uses.

use dxr_driver::{load, render, RenderOptions};
use std::path::Path;

fn sample() -> dxr_driver::Run {
    load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../samples/pinhole"))
        .expect("the sample loads")
}

#[test]
fn output_does_not_depend_on_thread_count() {
    let run = sample();
    let at = |threads| {
        let opts = RenderOptions {
            width: Some(77),
            height: Some(53),
            threads: Some(threads),
            ..Default::default()
        };
        render(&run, &opts)
            .expect("renders")
            .image
            .expect("an image")
    };
    let one = at(1);
    assert_eq!(one, at(2));
    assert_eq!(one, at(3));
}

#[test]
fn sample_covers_a_plausible_area() {
    // The octahedron's silhouette seen from the sample camera: a diamond of roughly a third of
    // the frame. The count is exact for a given camera, so a change in traversal or camera
    // conventions shows up here.
    let run = sample();
    let r = render(
        &run,
        &RenderOptions {
            width: Some(128),
            height: Some(128),
            ..Default::default()
        },
    )
    .unwrap();
    let mut red = 0;
    for y in 0..128 {
        for x in 0..128 {
            let c = r.image.as_ref().expect("an image").texel_f32(x, y);
            assert!(
                c == [1.0, 0.0, 0.0, 1.0] || c == [0.0, 0.0, 1.0, 1.0],
                "pixel ({x},{y}) = {c:?}"
            );
            red += (c[0] == 1.0) as u32;
        }
    }
    let frac = red as f64 / (128.0 * 128.0);
    assert!((0.2..0.45).contains(&frac), "red fraction {frac}");
    assert_eq!(r.stats.rays, 128 * 128);
}
