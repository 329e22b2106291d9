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

/// A mesh large enough that its triangles are prepared in parallel chunks still names its
/// first invalid triangle (an index or a coordinate out of range), whichever chunk finishes
/// first, and counts its inactive and degenerate triangles exactly.
#[test]
fn the_first_invalid_triangle_is_named_at_any_thread_count() {
    let base = stress::torus(1.2, 0.4, 300, 200, [0.0; 3]);
    assert!(base.indices.len() >= 100_000);
    let n = base.positions.len() as u32;
    let mut bad = base.clone();
    // Two bad indices, the later one in an earlier-finishing position of its own chunk.
    bad.indices[90_000] = [0, 1, n + 7];
    bad.indices[20_001][2] = n + 3;
    let mut far = base.clone();
    far.positions.push([0.0, 1e30, 0.0]);
    far.positions.push([f32::NAN, 0.0, 0.0]);
    far.indices[70_000] = [n, 1, 2];
    far.indices[3] = [n + 1, 1, 2];
    far.indices[10] = [5, 5, 6];
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        match pool.install(|| TriangleBlas::build(&bad)) {
            Err(dxr_scene::SceneError::IndexOutOfRange {
                triangle, index, ..
            }) => assert_eq!((triangle, index), (20_001, n + 3), "{threads} threads"),
            other => panic!("{threads} threads: {other:?}"),
        }
        match pool.install(|| TriangleBlas::build(&far)) {
            Err(dxr_scene::SceneError::CoordinateOutOfRange { index, value, .. }) => {
                assert_eq!((index, value), (70_000, 1e30), "{threads} threads")
            }
            other => panic!("{threads} threads: {other:?}"),
        }
        // Without the far vertex: one inactive (NaN x) and one degenerate triangle.
        let mut odd = far.clone();
        odd.indices[70_000] = base.indices[70_000];
        let blas = pool
            .install(|| TriangleBlas::build(&odd))
            .expect("it builds");
        assert_eq!(blas.unhittable(), (1, 1), "{threads} threads");
    }
}
