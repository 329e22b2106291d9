//! The stress suite: closed meshes built in code, rays aimed exactly at their vertices and
//! edges, and exact crossing counts (spec/precision.md). CI size: about 10^5 rays in all;
//! `cargo run --release -p dxr-bench -- accuracy` runs the same scenes at 10^7.

use dxr_scene::stress::{self, Crossings, Expect, HardRay, Rng, Tally};
use dxr_scene::{Decision, Instance, RayInput, Tlas, TriangleBlas, TriangleMesh};

fn run(blas: &TriangleBlas, rays: &[HardRay]) -> Tally {
    let mut t = Tally::default();
    for r in rays {
        t.add(stress::crossings(blas, &r.ray), r.expect);
    }
    t
}

fn assert_clean(what: &str, t: Tally) {
    assert!(t.clean(), "{what}: {t:?}");
    println!("{what}: {} rays, 0 leaks, 0 double hits", t.rays);
}

#[test]
fn cube_grid_vertices_and_edges_at_every_direction_scale() {
    let mesh = stress::cube_grid(8, 1.0, [0.0; 3]);
    let blas = TriangleBlas::build(&mesh).unwrap();
    let mut rng = Rng::new(1);
    let mut all = Tally::default();
    for k in (-30..=30).step_by(5) {
        let scale = 2f32.powi(k);
        let rays = stress::cube_rays(8, 1.0, [0.0; 3], 2_000, scale, &mut rng);
        let t = run(&blas, &rays);
        assert!(t.clean(), "direction scale 2^{k}: {t:?}");
        all.merge(t);
    }
    assert_clean("cube grid, scales 2^-30..2^30", all);
}

#[test]
fn translated_vertices_keep_exact_counts() {
    let mut all = Tally::default();
    for c in [1e4f32, 1e5, 1e6] {
        let center = [c, -c, c];
        let mesh = stress::cube_grid(8, 1.0, center);
        let blas = TriangleBlas::build(&mesh).unwrap();
        let rays = stress::cube_rays(8, 1.0, center, 8_000, 1.0, &mut Rng::new(2));
        let t = run(&blas, &rays);
        assert!(t.clean(), "cube at {c:e}: {t:?}");
        all.merge(t);
    }
    assert_clean("cube grid at 1e4..1e6", all);
}

#[test]
fn icosphere_vertices_from_inside_and_outside() {
    let mut all = Tally::default();
    for (radius, center) in [(1.0f32, [0.0f32; 3]), (100.0, [1e4, 2e4, -3e4])] {
        let mesh = stress::icosphere(4, radius, center);
        let blas = TriangleBlas::build(&mesh).unwrap();
        let rays =
            stress::convex_vertex_rays(&mesh, center, radius * 0.5, 10_000, &mut Rng::new(3));
        let t = run(&blas, &rays);
        assert!(t.clean(), "icosphere r={radius}: {t:?}");
        all.merge(t);
    }
    assert_clean("icosphere", all);
}

#[test]
fn torus_vertices_balance() {
    let mesh = stress::torus(2.0, 0.7, 96, 48, [0.5, 0.25, 0.0]);
    let blas = TriangleBlas::build(&mesh).unwrap();
    let rays = stress::closed_vertex_rays(&mesh, [0.5, 0.25, 0.0], 6.0, 15_000, &mut Rng::new(4));
    assert_clean("torus", run(&blas, &rays));
}

#[test]
fn grazing_rays_enter_the_face_they_graze() {
    let mesh = stress::cube_grid(8, 1.0, [0.0; 3]);
    let blas = TriangleBlas::build(&mesh).unwrap();
    let mut all = Tally::default();
    let mut rng = Rng::new(5);
    for e in 1..=8 {
        let angle = 10f64.powi(-e);
        let t = run(
            &blas,
            &stress::grazing_rays(8, 1.0, [0.0; 3], angle, 1_500, &mut rng),
        );
        assert!(t.clean(), "grazing at 1e-{e} rad: {t:?}");
        all.merge(t);
    }
    assert_clean("grazing 1e-1..1e-8 rad", all);
}

/// A hit at `t` counts for `tmin = t⁻` (the float below) and `tmax = t⁺`, never at `tmin = t`
/// or `tmax = t`: the BVH walk never culls a box the segment touches.
#[test]
fn hits_just_inside_the_extent_are_found() {
    let mut checked = 0;
    for c in [0.0f32, 1e4, 1e6] {
        let center = [c; 3];
        let mesh = stress::cube_grid(8, 1.0, center);
        let blas = TriangleBlas::build(&mesh).unwrap();
        for hr in stress::cube_rays(8, 1.0, center, 3_000, 1.0, &mut Rng::new(6)) {
            if hr.expect != Expect::Exactly(Crossings { front: 1, back: 1 }) {
                continue;
            }
            let Some(hit) = blas.closest_hit(&hr.ray) else {
                panic!("{:?} missed", hr.ray)
            };
            let t = hit.t;
            let with = |tmin: f32, tmax: f32| {
                stress::crossings(
                    &blas,
                    &RayInput {
                        tmin,
                        tmax,
                        ..hr.ray
                    },
                )
            };
            let below = f32::from_bits(t.to_bits() - 1);
            let above = f32::from_bits(t.to_bits() + 1);
            assert_eq!(
                with(below, f32::INFINITY).front,
                1,
                "tmin = t - 1 ulp, {hr:?}"
            );
            assert_eq!(with(t, f32::INFINITY).front, 0, "tmin = t, {hr:?}");
            assert_eq!(with(0.0, above).front, 1, "tmax = t + 1 ulp, {hr:?}");
            assert_eq!(with(0.0, t).front, 0, "tmax = t, {hr:?}");
            checked += 1;
        }
    }
    assert!(checked > 5_000, "{checked}");
    println!("extent edges: {checked} hits × 4 extents");
}

/// Instances translated to 1e6, rotated by quarter turns, scaled by 2 and mirrored (exact
/// transforms, so the object-space rays are exact): counts through the top-level traversal
/// match the untransformed ones, and mirroring does not change facing.
#[test]
fn instance_transforms_keep_exact_counts() {
    let mesh = stress::cube_grid(8, 1.0, [0.0; 3]);
    let blas = stress::opaque_blas(&mesh);
    let transforms: [[[f32; 4]; 3]; 4] = [
        [
            [1.0, 0.0, 0.0, 1e6],
            [0.0, 1.0, 0.0, -1e6],
            [0.0, 0.0, 1.0, 1e4],
        ],
        [
            [0.0, -1.0, 0.0, 1e5],
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, -1e5],
        ],
        [
            [2.0, 0.0, 0.0, -1e4],
            [0.0, 0.0, 2.0, 1e4],
            [0.0, -2.0, 0.0, 1e4],
        ],
        [
            [-1.0, 0.0, 0.0, 1e6],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ],
    ];
    let mut all = Tally::default();
    for m in transforms {
        let tlas = Tlas::build(vec![Instance {
            transform: m,
            id: 0,
            mask: 0xFF,
            contribution: 0,
            flags: 0,
            blas: Some(blas.clone()),
        }]);
        let apply = |p: [f32; 3]| {
            std::array::from_fn::<f32, 3, _>(|r| {
                m[r][0] * p[0] + m[r][1] * p[1] + m[r][2] * p[2] + m[r][3]
            })
        };
        let lin = |p: [f32; 3]| {
            std::array::from_fn::<f32, 3, _>(|r| m[r][0] * p[0] + m[r][1] * p[1] + m[r][2] * p[2])
        };
        let mut t = Tally::default();
        for hr in stress::cube_rays(8, 1.0, [0.0; 3], 5_000, 1.0, &mut Rng::new(7)) {
            // The world origin rounds; aim again from where it lands in object space (these
            // transforms map that point back exactly).
            let mut world = RayInput {
                origin: apply(hr.ray.origin),
                ..hr.ray
            };
            let o = tlas.object_ray(0, &world).origin;
            world.direction = lin(std::array::from_fn(|i| hr.target[i] - o[i]));
            let mut c = Crossings::default();
            tlas.traverse(&world, 0xFF, false, false, &mut |cand, _| {
                let (_, _, front) = cand.triangle.unwrap();
                if front {
                    c.front += 1;
                } else {
                    c.back += 1;
                }
                Decision::Ignore
            });
            t.add(c, hr.expect);
        }
        assert!(t.clean(), "transform {m:?}: {t:?}");
        all.merge(t);
    }
    assert_clean("instances at 1e4..1e6, rotated, scaled, mirrored", all);
}

/// Degenerate triangles (a repeated vertex, three collinear vertices) never hit; a closed
/// tetrahedron one ulp across still balances.
#[test]
fn degenerate_and_sub_ulp_triangles() {
    let mut mesh = stress::cube_grid(4, 1.0, [0.0; 3]);
    let n = mesh.positions.len() as u32;
    mesh.positions
        .extend([[0.5, 0.5, 1.0], [0.75, 0.75, 1.0], [1.0, 1.0, 1.0]]);
    mesh.indices
        .extend([[n, n + 1, n + 2], [n, n, n + 1], [0, 0, 0]]);
    let blas = TriangleBlas::build(&mesh).unwrap();
    let t = run(
        &blas,
        &stress::cube_rays(4, 1.0, [0.0; 3], 10_000, 1.0, &mut Rng::new(8)),
    );
    assert_clean("cube with degenerate triangles", t);

    let u = f32::EPSILON;
    let tet = TriangleMesh {
        positions: vec![
            [1.0, 1.0, 1.0],
            [1.0 + u, 1.0, 1.0],
            [1.0, 1.0 + u, 1.0],
            [1.0, 1.0, 1.0 + u],
        ],
        indices: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    };
    let blas = TriangleBlas::build(&tet).unwrap();
    let mut t = Tally::default();
    let mut hits = 0;
    let mut rng = Rng::new(9);
    for _ in 0..5_000 {
        let d = rng.direction();
        let o = glam::Vec3A::from((glam::DVec3::ONE + d * 4.0).as_vec3());
        let target = glam::Vec3A::splat(1.0) + glam::Vec3A::splat(u * 0.25);
        let ray = RayInput {
            origin: o.to_array(),
            direction: (target - o).to_array(),
            tmin: 0.0,
            tmax: f32::INFINITY,
        };
        let c = stress::crossings(&blas, &ray);
        hits += (c.front > 0) as u32;
        t.add(c, Expect::Balanced { inside: false });
    }
    assert!(hits > 100, "the sub-ulp tetrahedron is hit ({hits})");
    assert_clean("sub-ulp tetrahedron", t);
}

/// Hits at tiny `t` are found (obvhs's own walk dropped every box entered before t = 1e-4): rays
/// start 2^-10 … 2^-120 in front of grid points of a face (the cube's top face is the plane
/// z = 0, so such heights are representable), at slants, and must enter there.
#[test]
fn hits_at_tiny_t_are_found() {
    let mesh = stress::cube_grid(8, 1.0, [0.0, 0.0, -1.0]);
    let blas = TriangleBlas::build(&mesh).unwrap();
    let mut rng = Rng::new(10);
    let mut n = 0;
    for e in (10..=120).step_by(10) {
        let gap = 2f32.powi(-e);
        for _ in 0..200 {
            let (i, j) = (1 + rng.next_u64() % 15, 1 + rng.next_u64() % 15);
            let target = [-1.0 + i as f32 / 8.0, -1.0 + j as f32 / 8.0, 0.0];
            let d = rng.direction();
            let dir = [d.x as f32 * 0.5, d.y as f32 * 0.5, -1.0];
            // The origin lies `gap` above the face along the (unnormalized) direction, so the
            // hit is at t ≈ gap.
            let origin = [target[0] - dir[0] * gap, target[1] - dir[1] * gap, gap];
            let ray = RayInput {
                origin,
                direction: dir,
                tmin: 0.0,
                tmax: f32::INFINITY,
            };
            let c = stress::crossings(&blas, &ray);
            assert_eq!(c, Crossings { front: 1, back: 1 }, "gap 2^-{e}: {ray:?}");
            n += 1;
        }
    }
    println!("tiny t: {n} rays, 0 leaks");
}

/// Nearly axis-parallel rays from 10^5 away (obvhs's walk leaked half of them): directions
/// within 10^-3 … 10^-7 rad of −z toward interior face points of a cube at the origin.
#[test]
fn near_axis_rays_from_far_away() {
    let mesh = stress::cube_grid(8, 1.0, [0.0; 3]);
    let blas = TriangleBlas::build(&mesh).unwrap();
    let mut rng = Rng::new(11);
    let mut t = Tally::default();
    for e in 3..=7 {
        let tilt = 10f64.powi(-e);
        for _ in 0..1_000 {
            let (i, j) = (1 + rng.next_u64() % 15, 1 + rng.next_u64() % 15);
            let target = glam::DVec3::new(-1.0 + i as f64 / 8.0, -1.0 + j as f64 / 8.0, 1.0);
            let a = std::f64::consts::TAU * rng.unit();
            let back = glam::DVec3::new(tilt * a.cos(), tilt * a.sin(), 1.0).normalize();
            let o = (target + back * 1e5).as_vec3();
            let d = target.as_vec3() - o;
            let ray = RayInput {
                origin: o.to_array(),
                direction: d.to_array(),
                tmin: 0.0,
                tmax: f32::INFINITY,
            };
            t.add(
                stress::crossings(&blas, &ray),
                Expect::Exactly(Crossings { front: 1, back: 1 }),
            );
        }
    }
    assert_clean("near-axis rays from 1e5", t);
}
