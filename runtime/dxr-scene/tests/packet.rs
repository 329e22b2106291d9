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
