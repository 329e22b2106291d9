//! The opaque-triangle walk (`Tlas::nearest_triangle`, the fast path of a TraceRay that can
//! meet only opaque triangles) finds exactly what the general visitor walk commits: the same
//! instance, geometry, primitive, t and barycentrics, bit for bit, for the closest hit and for
//! the first hit (ACCEPT_FIRST_HIT_AND_END_SEARCH), over instances with transforms, masks and
//! several geometries, on rays aimed at shared vertices and edges. Also what a top-level
//! structure over shared structures reports of their builds.

use dxr_scene::stress::{self, Rng};
use dxr_scene::{
    Blas, BlasGeometry, Decision, Geometry, Instance, InstanceHit, RayInput, Tlas, TriangleBlas,
    TriangleHit,
};
use std::sync::Arc;

fn tri(mesh: dxr_scene::TriangleMesh) -> BlasGeometry {
    BlasGeometry {
        geometry: Geometry::Triangles(TriangleBlas::build(&mesh).unwrap()),
        opaque: true,
        no_duplicate_anyhit: false,
        omm: None,
    }
}

fn scene() -> Tlas {
    let cubes = Arc::new(Blas {
        geometries: vec![
            tri(stress::cube_grid(6, 1.0, [0.0; 3])),
            tri(stress::icosphere(3, 0.6, [0.0; 3])),
            // Boxes are skipped by the opaque walk, as by a visitor that ignores them.
            BlasGeometry {
                geometry: Geometry::Aabbs(
                    dxr_scene::AabbBlas::build(&[[-0.2, -0.2, -0.2, 0.2, 0.2, 0.2]]).unwrap(),
                ),
                opaque: true,
                no_duplicate_anyhit: false,
                omm: None,
            },
        ],
    });
    let torus = Arc::new(Blas {
        geometries: vec![tri(stress::torus(1.5, 0.4, 24, 12, [0.0; 3]))],
    });
    let inst = stress::instance;
    Tlas::build(vec![
        inst(dxr_scene::IDENTITY, 0xFF, &cubes),
        // Overlapping the first: the nearest hit may come from either.
        inst(
            [
                [0.0, -1.0, 0.0, 0.5],
                [1.0, 0.0, 0.0, 0.25],
                [0.0, 0.0, 1.0, 0.0],
            ],
            0x02,
            &cubes,
        ),
        inst(
            [
                [2.0, 0.0, 0.0, 0.0],
                [0.0, 0.0, -1.0, 0.0],
                [0.0, 1.0, 0.0, 0.0],
            ],
            0x05,
            &torus,
        ),
    ])
}

/// The general walk with a visitor that commits every triangle (and ends at the first with
/// `first`), as TraceRay's visitor does for opaque triangles.
fn general(tlas: &Tlas, ray: &RayInput, mask: u32, first: bool) -> Option<InstanceHit> {
    let mut best = None;
    tlas.traverse(ray, mask, false, true, &mut |c, _| match c.triangle {
        Some((t, barycentrics, front_face)) => {
            best = Some(InstanceHit {
                instance: c.instance,
                geometry: c.geometry,
                hit: TriangleHit {
                    t,
                    barycentrics,
                    primitive: c.primitive,
                    front_face,
                },
            });
            if first {
                Decision::End
            } else {
                Decision::Commit(t)
            }
        }
        None => Decision::Ignore,
    });
    best
}

fn bits(h: Option<InstanceHit>) -> Option<(u32, u32, u32, u32, [u32; 2], bool)> {
    h.map(|h| {
        (
            h.instance,
            h.geometry,
            h.hit.primitive,
            h.hit.t.to_bits(),
            h.hit.barycentrics.map(f32::to_bits),
            h.hit.front_face,
        )
    })
}

#[test]
fn opaque_walk_matches_the_visitor_walk() {
    let tlas = scene();
    assert!(tlas.summary().has_boxes && tlas.summary().opaque);
    assert_eq!(tlas.summary().max_geometries, 3);
    let mut rng = Rng::new(11);
    let mut rays: Vec<RayInput> = stress::cube_rays(6, 1.0, [0.0; 3], 4_000, 1.0, &mut rng)
        .into_iter()
        .map(|h| h.ray)
        .collect();
    for _ in 0..4_000 {
        let d = rng.direction();
        let o = rng.direction() * 4.0;
        rays.push(RayInput {
            origin: [o.x as f32, o.y as f32, o.z as f32],
            direction: [d.x as f32, d.y as f32, d.z as f32],
            tmin: (rng.unit() * 0.5) as f32,
            tmax: if rng.unit() < 0.2 { 3.0 } else { 1e30 },
        });
    }
    let (mut hits, mut compared) = (0, 0);
    for ray in &rays {
        for mask in [0xFF, 0x01, 0x02, 0x04, 0x00] {
            for first in [false, true] {
                let want = general(&tlas, ray, mask, first);
                let got = tlas.nearest_triangle(ray, mask, first);
                assert_eq!(
                    bits(got),
                    bits(want),
                    "ray {ray:?} mask {mask:#x} first {first}"
                );
                hits += got.is_some() as u32;
                compared += 1;
            }
        }
    }
    // The comparison must see real hits, from every instance.
    assert!(hits > compared / 4, "{hits} hits of {compared}");
    for i in 0..3 {
        assert!(rays
            .iter()
            .any(|r| tlas.nearest_triangle(r, 0xFF, false).map(|h| h.instance) == Some(i)));
    }
}

#[test]
fn summary_reads_opacity_boxes_and_contributions() {
    let blas = Arc::new(Blas {
        geometries: vec![BlasGeometry {
            geometry: Geometry::Triangles(
                TriangleBlas::build(&stress::cube_grid(1, 1.0, [0.0; 3])).unwrap(),
            ),
            opaque: false,
            no_duplicate_anyhit: false,
            omm: None,
        }],
    });
    let inst = |flags, contribution| Instance {
        transform: dxr_scene::IDENTITY,
        id: 0,
        mask: 0xFF,
        contribution,
        flags,
        blas: Some(blas.clone()),
    };
    let s = Tlas::build(vec![inst(0, 3)]).summary();
    assert!(!s.opaque && !s.has_boxes);
    assert_eq!((s.max_contribution, s.max_geometries), (3, 1));
    // FORCE_OPAQUE makes a non-opaque geometry opaque; FORCE_OPAQUE wins over FORCE_NON_OPAQUE.
    assert!(Tlas::build(vec![inst(0x4, 0)]).summary().opaque);
    assert!(Tlas::build(vec![inst(0xC, 0)]).summary().opaque);
    assert!(!Tlas::build(vec![inst(0x4, 0), inst(0, 7)]).summary().opaque);
    assert_eq!(
        Tlas::build(vec![inst(0x4, 0), inst(0x4, 0x1FF_FFFF)])
            .summary()
            .max_contribution,
        0xFF_FFFF
    );
    let empty = Tlas::build(vec![]).summary();
    assert!(empty.opaque && !empty.has_boxes && empty.max_geometries == 0);
}

/// `Tlas::build_phases` sums the build stages of the triangle structures its instances use,
/// a structure shared by several instances once (it was built once), and skips inactive
/// instances.
#[test]
fn build_phases_count_a_shared_structure_once() {
    let a = TriangleBlas::build(&stress::icosphere(3, 1.0, [0.0; 3])).unwrap();
    let b = TriangleBlas::build(&stress::torus(1.5, 0.4, 24, 12, [0.0; 3])).unwrap();
    let (pa, pb) = (a.phases, b.phases);
    let blas = |t: TriangleBlas| {
        Arc::new(Blas {
            geometries: vec![BlasGeometry {
                geometry: Geometry::Triangles(t),
                opaque: true,
                no_duplicate_anyhit: false,
                omm: None,
            }],
        })
    };
    let (shared, other) = (blas(a), blas(b));
    let inst = |blas: Option<&Arc<Blas>>| Instance {
        transform: dxr_scene::IDENTITY,
        id: 0,
        mask: 0xFF,
        contribution: 0,
        flags: 0,
        blas: blas.cloned(),
    };
    let tlas = Tlas::build(vec![
        inst(Some(&shared)),
        inst(Some(&other)),
        inst(Some(&shared)),
        inst(None),
    ]);
    let mut want = pa;
    want += pb;
    assert_eq!(tlas.build_phases(), want);
    // Each structure's PLOC took some time, so counting the shared one twice would show.
    assert!(pa.ploc > std::time::Duration::ZERO && pb.ploc > std::time::Duration::ZERO);
    assert_eq!(Tlas::build(Vec::new()).build_phases(), Default::default());
}
