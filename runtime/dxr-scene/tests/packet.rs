//! The 8-ray packet walk (`TriangleBlas::closest_hits_packet`) finds exactly what each ray's
//! own walk finds: the same primitive, t, barycentrics and facing, bit for bit, on coherent
//! packets aimed at shared vertices and edges, on packets whose rays diverge, and where the
//! lanes' extents differ.

use dxr_scene::stress::{self, Rng};
use dxr_scene::{RayInput, TriangleBlas, TriangleHit};

fn same(a: &Option<TriangleHit>, b: &Option<TriangleHit>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => {
            a.primitive == b.primitive
                && a.t.to_bits() == b.t.to_bits()
                && a.barycentrics.map(f32::to_bits) == b.barycentrics.map(f32::to_bits)
                && a.front_face == b.front_face
        }
        _ => false,
    }
}

/// Walks `rays` through `tlas` as one packet (`Tlas::nearest_triangles_packet`, its output
/// first filled with a hit no walk finds) and compares every lane, bit for bit, with the ray's
/// own walk; a mask that selects no instance walks no ray. Returns (rays walked in the packet,
/// hits, misses).
fn compare_with_single_rays(
    tlas: &dxr_scene::Tlas,
    rays: &[RayInput],
    mask: u32,
    first: bool,
    n: usize,
) -> (usize, usize, usize) {
    use dxr_scene::InstanceHit;
    let same = |a: &Option<InstanceHit>, b: &Option<InstanceHit>| match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => {
            a.instance == b.instance && a.geometry == b.geometry && same(&Some(a.hit), &Some(b.hit))
        }
        _ => false,
    };
    let stale = InstanceHit {
        instance: 9,
        geometry: 9,
        hit: TriangleHit {
            t: -1.0,
            barycentrics: [0.0; 2],
            primitive: 9,
            front_face: false,
        },
    };
    let mut out = [Some(stale); 8];
    let took = tlas.nearest_triangles_packet(rays, mask, first, &mut out);
    if mask & 0x01 == 0 {
        assert_eq!(took, 0, "the mask selects no instance: no ray walked");
    }
    let (mut hits, mut misses) = (0, 0);
    for (k, r) in rays.iter().enumerate() {
        let want = tlas.nearest_triangle(r, mask, first);
        assert!(
            same(&out[k], &want),
            "packet {n} lane {k} (mask {mask:#x}, first {first}): {:?} against {want:?}",
            out[k]
        );
        hits += want.is_some() as usize;
        misses += want.is_none() as usize;
    }
    (took, hits, misses)
}

#[test]
fn packets_hit_what_single_rays_hit() {
    let meshes = [
        stress::cube_grid(8, 1.0, [0.0; 3]),
        stress::icosphere(4, 0.9, [0.1, -0.05, 0.0]),
        stress::torus(1.2, 0.4, 32, 16, [0.0; 3]),
    ];
    let mut rng = Rng::new(11);
    let (mut packets, mut walked, mut hits) = (0, 0, 0);
    for mesh in &meshes {
        let blas = TriangleBlas::build(mesh).unwrap();
        let verts = &mesh.positions;
        for n in 0..1500 {
            let origin = rng.direction() * 4.0;
            let o = [origin.x as f32, origin.y as f32, origin.z as f32];
            // Eight rays from one origin: at a vertex and its neighbourhood (shared edges and
            // vertices), or spread over the whole mesh (divergent), some with short extents.
            let centre = verts[(rng.next_u64() % verts.len() as u64) as usize];
            let rays: Vec<RayInput> = (0..8)
                .map(|k| {
                    let target = if n % 3 == 0 {
                        verts[(rng.next_u64() % verts.len() as u64) as usize]
                    } else if k == 0 {
                        centre
                    } else {
                        let j = rng.direction() * 0.02;
                        [
                            centre[0] + j.x as f32,
                            centre[1] + j.y as f32,
                            centre[2] + j.z as f32,
                        ]
                    };
                    let d = [target[0] - o[0], target[1] - o[1], target[2] - o[2]];
                    RayInput {
                        origin: o,
                        direction: d,
                        tmin: if k == 5 { 0.9 } else { 0.0 },
                        tmax: if k == 3 { 0.8 } else { f32::INFINITY },
                    }
                })
                .collect();
            let mut out = [None; 8];
            walked += blas.closest_hits_packet(&rays, &mut out) as u32;
            for (k, r) in rays.iter().enumerate() {
                let want = blas.closest_hit(r);
                assert!(
                    same(&out[k], &want),
                    "lane {k} of packet {n}: {:?} against {want:?}",
                    out[k]
                );
                hits += want.is_some() as u32;
            }
            packets += 1;
        }
    }
    println!(
        "{packets} packets ({walked} walked as packets), {hits} of {} rays hit",
        packets * 8
    );
    assert!(hits > packets * 4, "the packets mostly hit: {hits}");
    if std::is_x86_feature_detected!("avx2") {
        assert!(
            walked > packets / 2,
            "most packets share an octant: {walked}"
        );
    }
}

/// `Tlas::nearest_triangles_packet` (TraceRay's packet path) finds what `Tlas::nearest_triangle`
/// finds, nearest and first hits alike, on one scaled, rotated and moved instance, with rays
/// that miss its box, a mask that rejects it, and two overlapping instances (the second, at the
/// origin, turns the rays' octant in the first's space differently); it reports how many rays
/// the packet walk took.
#[test]
fn top_level_packets_hit_what_single_rays_hit() {
    use dxr_scene::{Instance, Tlas};
    let mesh = stress::icosphere(4, 0.9, [0.0; 3]);
    let blas = stress::opaque_blas(&mesh);
    // Scaled by 2 along x, turned 90° about z, moved to (3, 0, 0).
    let instance = |transform| Instance {
        transform,
        id: 0,
        mask: 0x01,
        contribution: 0,
        flags: 0,
        blas: Some(blas.clone()),
    };
    let moved = [
        [0.0, -1.0, 0.0, 3.0],
        [2.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ];
    let one = Tlas::build(vec![instance(moved)]);
    let two = Tlas::build(vec![instance(moved), instance(dxr_scene::IDENTITY)]);
    let mut rng = Rng::new(23);
    let (mut walked, mut hits) = (0usize, 0usize);
    for n in 0..600 {
        let o = rng.direction() * 6.0;
        let rays: Vec<RayInput> = (0..8)
            .map(|k| {
                // Aimed near the instance's centre; lane 7 of every third packet far off.
                let spread = if n % 3 == 0 && k == 7 { 20.0 } else { 1.2 };
                let j = rng.direction() * spread;
                let d = [
                    (3.0 + j.x - o.x) as f32,
                    (j.y - o.y) as f32,
                    (j.z - o.z) as f32,
                ];
                RayInput {
                    origin: [o.x as f32, o.y as f32, o.z as f32],
                    direction: d,
                    tmin: 0.0,
                    tmax: if k == 2 { 0.5 } else { f32::INFINITY },
                }
            })
            .collect();
        for (tlas, mask) in [(&one, 0xFF), (&one, 0x02), (&two, 0xFF)] {
            for first in [false, true] {
                let (took, hit, _) = compare_with_single_rays(tlas, &rays, mask, first, n);
                walked += took;
                hits += hit;
            }
        }
    }
    println!("{walked} rays walked in packets, {hits} hits");
    assert!(hits > 2000, "the rays mostly hit: {hits}");
    if std::is_x86_feature_detected!("avx2") {
        assert!(walked > 3000, "most rays are walked in packets: {walked}");
    }
}

/// The direct path of `Tlas::nearest_triangles_packet` for one identity instance of one triangle
/// geometry (its rays' box tests as lanes) finds what `Tlas::nearest_triangle` finds: rays
/// aimed at shared vertices, rays that miss the instance's box or end before it, a mask that
/// rejects the instance, packets of fewer than 8 rays, and packets of mixed octants (which take
/// the general path).
#[test]
fn single_identity_instance_packets_hit_what_single_rays_hit() {
    use dxr_scene::{Instance, Tlas};
    let mesh = stress::icosphere(3, 0.9, [0.1, 0.0, -0.2]);
    let verts = mesh.positions.clone();
    let blas = stress::opaque_blas(&mesh);
    let tlas = Tlas::build(vec![Instance {
        transform: dxr_scene::IDENTITY,
        id: 5,
        mask: 0x01,
        contribution: 0,
        flags: 0,
        blas: Some(blas),
    }]);
    let mut rng = Rng::new(41);
    let (mut walked, mut hits, mut missed) = (0usize, 0usize, 0usize);
    for n in 0..1200 {
        let o = rng.direction() * 5.0;
        let o = [o.x as f32, o.y as f32, o.z as f32];
        let count = [8, 8, 8, 5, 1][n % 5];
        let rays: Vec<RayInput> = (0..count)
            .map(|k| {
                let target = match (n % 4, k) {
                    // A vertex exactly, or next to one.
                    (0, _) => verts[(rng.next_u64() % verts.len() as u64) as usize],
                    // Past the box (the sphere's radius is 0.9), or in the other direction.
                    (1, 6) => [o[0] * 0.2 + 3.0, o[1] * 0.2 - 3.0, 0.0],
                    (2, 7) => [2.0 * o[0], 2.0 * o[1], 2.0 * o[2]],
                    _ => {
                        let j = rng.direction() * 0.8;
                        [j.x as f32, j.y as f32, j.z as f32]
                    }
                };
                let mut direction = [target[0] - o[0], target[1] - o[1], target[2] - o[2]];
                if n % 4 == 3 && k == 5 {
                    // Parallel to the y slabs: inside them or outside, a NaN plane distance
                    // when the origin lies on one.
                    direction[1] = 0.0;
                }
                RayInput {
                    origin: o,
                    direction,
                    tmin: if k == 4 { 0.95 } else { 0.0 },
                    // Lane 2 ends before the box, lane 3 about at the sphere.
                    tmax: match k {
                        2 => 0.3,
                        3 => 0.85,
                        _ => f32::INFINITY,
                    },
                }
            })
            .collect();
        for mask in [0xFF, 0x02] {
            for first in [false, true] {
                let (took, hit, miss) = compare_with_single_rays(&tlas, &rays, mask, first, n);
                assert!(took <= count);
                walked += took;
                hits += hit;
                missed += miss;
            }
        }
    }
    println!("{walked} rays walked in packets, {hits} hits, {missed} misses");
    assert!(hits > 5000 && missed > 5000, "hits {hits}, misses {missed}");
    if std::is_x86_feature_detected!("avx2") {
        assert!(walked > 4000, "most rays are walked in packets: {walked}");
    }
}

/// `Tlas::enters_no_instance` (which lets a packet lane's ray skip waiting for its packet) is
/// true only for rays that hit nothing: rays aimed at the vertices that bound each instance
/// (hits on the boxes' faces), near them and far off, with short extents and masks that reject
/// one instance or both; it is false for every ray of a structure with more instances than it
/// tests.
#[test]
fn rays_entering_no_instance_box_hit_nothing() {
    use dxr_scene::Tlas;
    let mesh = stress::icosphere(3, 0.9, [0.1, 0.0, -0.2]);
    let blas = stress::opaque_blas(&mesh);
    let instance = |transform, mask| stress::instance(transform, mask, &blas);
    let moved = |x: f32| {
        [
            [1.0, 0.0, 0.0, x],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ]
    };
    let one = Tlas::build(vec![instance(dxr_scene::IDENTITY, 0x01)]);
    let two = Tlas::build(vec![
        instance(dxr_scene::IDENTITY, 0x01),
        instance(moved(3.0), 0x02),
    ]);
    let many = Tlas::build(
        (0..=Tlas::FEW_INSTANCES)
            .map(|i| instance(moved(3.0 * i as f32), 0x01))
            .collect(),
    );
    // The vertices with an extreme coordinate: they lie on the instance's box.
    let extreme: Vec<[f32; 3]> = (0..3)
        .flat_map(|a| {
            let lo = *mesh
                .positions
                .iter()
                .min_by(|p, q| p[a].total_cmp(&q[a]))
                .unwrap();
            let hi = *mesh
                .positions
                .iter()
                .max_by(|p, q| p[a].total_cmp(&q[a]))
                .unwrap();
            [lo, hi]
        })
        .collect();
    let mut rng = Rng::new(31);
    let (mut none, mut some, mut hits) = (0, 0, 0);
    for n in 0..6000 {
        let o = rng.direction() * 5.0;
        let shift = if n % 4 == 1 { 3.0 } else { 0.0 };
        let target = match n % 3 {
            0 => {
                let v = extreme[n / 3 % extreme.len()];
                [v[0] + shift, v[1], v[2]]
            }
            1 => {
                let j = rng.direction() * 1.3;
                [(j.x + shift as f64) as f32, j.y as f32, j.z as f32]
            }
            _ => {
                let j = rng.direction() * 8.0;
                [j.x as f32, j.y as f32, j.z as f32]
            }
        };
        let origin = [o.x as f32, o.y as f32, o.z as f32];
        let ray = RayInput {
            origin,
            direction: [
                target[0] - origin[0],
                target[1] - origin[1],
                target[2] - origin[2],
            ],
            tmin: 0.0,
            tmax: if n % 5 == 0 { 0.9 } else { f32::INFINITY },
        };
        for mask in [0xFF, 0x01, 0x02] {
            for tlas in [&one, &two] {
                let hit = tlas.nearest_triangle(&ray, mask, false);
                if tlas.enters_no_instance(&ray, mask) {
                    assert!(
                        hit.is_none(),
                        "ray {n}, mask {mask:#x}: {ray:?} hits {hit:?}"
                    );
                    none += 1;
                } else {
                    some += 1;
                }
                hits += hit.is_some() as u32;
            }
            assert!(
                !many.enters_no_instance(&ray, mask),
                "too many instances to tell"
            );
        }
    }
    println!("{none} rays enter no box, {some} enter one, {hits} hit");
    assert!(
        none > 5000 && some > 5000 && hits > 5000,
        "{none} / {some} / {hits}"
    );
}
