//! The BVH builder runs on rayon's threads (obvhs's `parallel` feature). The tree it builds
//! must not depend on how many there are: a render at `--threads 1` and one at `--threads 2`
//! walk the same nodes, so their heatmaps and any-hit orders agree. Checked through the walk's
//! own counts, ray by ray, on a mesh large enough for every parallel stage of the builder
//! (obvhs splits its work from 4,000 primitives on, its widest stages from 500,000).

use dxr_scene::stress::{self, Rng};
use dxr_scene::{RayInput, TriangleBlas, TriangleMesh, WalkCounter};

fn build_on(threads: usize, mesh: &TriangleMesh) -> TriangleBlas {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool")
        .install(|| TriangleBlas::build(mesh).expect("the BVH builds"))
}

/// Nodes visited, triangles tested, and the primitive and t (bits) of the closest hit.
type Walk = (u64, u64, Option<(u32, u32)>);

fn walks(blas: &TriangleBlas, rays: &[RayInput]) -> Vec<Walk> {
    rays.iter()
        .map(|r| {
            let counter = WalkCounter::default();
            let mut best = None;
            blas.candidates_counted(r, &counter, &mut |prim, (t, _, _)| {
                best = Some((prim, t.to_bits()));
                Some(t)
            });
            (counter.nodes(), counter.triangles(), best)
        })
        .collect()
}

#[test]
fn the_tree_does_not_depend_on_the_thread_count() {
    // 2 × 800 × 400 = 640,000 triangles.
    let mesh = stress::torus(1.2, 0.4, 800, 400, [0.0; 3]);
    assert!(mesh.indices.len() >= 500_000);
    let mut rng = Rng::new(5);
    let rays: Vec<RayInput> = (0..4000)
        .map(|_| {
            let o = rng.direction() * 3.0;
            let target = rng.direction() * 0.8;
            let d = target - o;
            RayInput {
                origin: [o.x as f32, o.y as f32, o.z as f32],
                direction: [d.x as f32, d.y as f32, d.z as f32],
                tmin: 0.0,
                tmax: f32::INFINITY,
            }
        })
        .collect();
    let one = walks(&build_on(1, &mesh), &rays);
    let two = walks(&build_on(2, &mesh), &rays);
    let hits = one.iter().filter(|w| w.2.is_some()).count();
    assert!(hits > 1000, "the rays aim at the torus: {hits} hit");
    let differ = one.iter().zip(&two).filter(|(a, b)| a != b).count();
    assert_eq!(
        differ,
        0,
        "{differ} of {} walks differ between 1 and 2 build threads",
        rays.len()
    );
}
