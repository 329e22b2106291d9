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
    use dxr_scene::{Blas, BlasGeometry, Geometry, Instance, InstanceHit, Tlas};
    use std::sync::Arc;
    let mesh = stress::icosphere(4, 0.9, [0.0; 3]);
    let blas = Arc::new(Blas {
        geometries: vec![BlasGeometry {
            geometry: Geometry::Triangles(TriangleBlas::build(&mesh).unwrap()),
            opaque: true,
            no_duplicate_anyhit: false,
            omm: None,
        }],
    });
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
        let same = |a: &Option<InstanceHit>, b: &Option<InstanceHit>| match (a, b) {
            (None, None) => true,
            (Some(a), Some(b)) => {
                a.instance == b.instance && a.geometry == b.geometry && {
                    let (a, b) = (a.hit, b.hit);
                    a.primitive == b.primitive
                        && a.t.to_bits() == b.t.to_bits()
                        && a.barycentrics.map(f32::to_bits) == b.barycentrics.map(f32::to_bits)
                        && a.front_face == b.front_face
                }
            }
            _ => false,
        };
        for (tlas, mask) in [(&one, 0xFF), (&one, 0x02), (&two, 0xFF)] {
            for first in [false, true] {
                let mut out = [None; 8];
                let took = tlas.nearest_triangles_packet(&rays, mask, first, &mut out);
                if mask != 0xFF {
                    assert_eq!(took, 0, "no instance is selected, no ray walked");
                }
                walked += took;
                for (k, r) in rays.iter().enumerate() {
                    let want = tlas.nearest_triangle(r, mask, first);
                    assert!(
                        same(&out[k], &want),
                        "packet {n} lane {k} (mask {mask:#x}, first {first}): {:?} against {want:?}",
                        out[k]
                    );
                    hits += want.is_some() as usize;
                }
            }
        }
    }
    println!("{walked} rays walked in packets, {hits} hits");
    assert!(hits > 2000, "the rays mostly hit: {hits}");
    if std::is_x86_feature_detected!("avx2") {
        assert!(walked > 3000, "most rays are walked in packets: {walked}");
    }
}
