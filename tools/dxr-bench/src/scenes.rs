//! `dxr-bench scenes`: `samples/lambert` on the shared meshes (bunny, kitchen, dragon; each
//! skipped with a note when absent), with one primary ray per pixel, and again with a shadow
//! ray from every hit (`ACCEPT_FIRST_HIT_AND_END_SEARCH | SKIP_CLOSEST_HIT_SHADER`, a miss
//! shader marking the light visible), each against, in the same run and on the same BVH:
//! - a hand-written Rust renderer doing the same work (rays, closest hit, Lambert shading from
//!   the triangle's vertices, the shadow ray as an occlusion query);
//! - the traversal alone (the same rays through `closest_hit` and the occlusion query, no
//!   shading),
//!
//! at 1 and 2 threads. Prints ms, ns per ray and the ratios (throughput of dxr-run / other:
//! higher is better for dxr-run), and how many pixels differ from the hand-written image.

use dxr_driver::{camera_basis, load, render, RenderOptions};
use dxr_runtime::AccelerationStructure;
use dxr_scene::{RayInput, TriangleMesh};
use glam::{Vec2, Vec3, Vec3A};
use obvhs::cwbvh::CwBvh;
use rayon::prelude::*;
use std::path::Path;
use std::time::{Duration, Instant};

const SIZE: u32 = 1024;
const RUNS: usize = 7;
const TILE: u32 = 16;

/// The shadow variant of `samples/lambert/lambert.hlsl`: the closest-hit shader traces a
/// shadow ray towards the light from the hit point, offset along the normal.
fn shadow_shader(lambert: &str) -> String {
    let shade = "    float lambert = saturate(dot(n, normalize(lightDir)));\n";
    assert!(
        lambert.contains(shade),
        "samples/lambert/lambert.hlsl changed"
    );
    lambert
        .replace(
            "struct Payload { float3 color; };",
            "struct Payload { float3 color; };\nstruct ShadowPayload { float visible; };",
        )
        .replace(
            shade,
            "    float lambert = saturate(dot(n, normalize(lightDir)));\n    \
             if (lambert > 0) {\n        \
             RayDesc s;\n        \
             s.Origin = WorldRayOrigin() + RayTCurrent() * WorldRayDirection() + n * 1e-4;\n        \
             s.Direction = normalize(lightDir);\n        \
             s.TMin = 0;\n        \
             s.TMax = 1e30;\n        \
             ShadowPayload sp = { 0 };\n        \
             TraceRay(scene, RAY_FLAG_ACCEPT_FIRST_HIT_AND_END_SEARCH | RAY_FLAG_SKIP_CLOSEST_HIT_SHADER, 0xFF, 0, 1, 1, s, sp);\n        \
             lambert *= sp.visible;\n    \
             }\n",
        )
        + "\n[shader(\"miss\")]\nvoid ShadowMiss(inout ShadowPayload sp) { sp.visible = 1; }\n"
}

struct Scene {
    mesh: TriangleMesh,
    accel: AccelerationStructure,
    pos: Vec3,
    basis: (Vec3, Vec3, Vec3),
    light: Vec3,
    albedo: Vec3,
    ambient: f32,
}

fn tiles() -> Vec<(u32, u32)> {
    (0..SIZE)
        .step_by(TILE as usize)
        .flat_map(|y| (0..SIZE).step_by(TILE as usize).map(move |x| (x, y)))
        .collect()
}

fn primary(s: &Scene, x: u32, y: u32) -> RayInput {
    let (u, v, w) = s.basis;
    let center = (Vec2::new(x as f32, y as f32) + 0.5) / Vec2::splat(SIZE as f32);
    let ndc = Vec2::new(2.0, -2.0) * center + Vec2::new(-1.0, 1.0);
    let dir = (ndc.x * u + ndc.y * v + w).normalize();
    RayInput {
        origin: s.pos.to_array(),
        direction: dir.to_array(),
        tmin: 0.0,
        tmax: 1e30,
    }
}

impl Scene {
    /// The face normal of triangle `primitive`, turned towards where `ray` comes from (the
    /// sample's closest-hit shader).
    fn facing_normal(&self, ray: &RayInput, primitive: u32) -> Vec3 {
        let tri = self.mesh.indices[primitive as usize];
        let p = |i: u32| Vec3::from_array(self.mesh.positions[i as usize]);
        let (v0, v1, v2) = (p(tri[0]), p(tri[1]), p(tri[2]));
        let n = (v1 - v0).cross(v2 - v0).normalize();
        if n.dot(Vec3::from_array(ray.direction)) > 0.0 {
            -n
        } else {
            n
        }
    }

    /// The shadow ray from the hit at `t` along `ray`, offset along `n` (the sample's).
    fn shadow_ray(&self, ray: &RayInput, t: f32, n: Vec3) -> RayInput {
        let o = Vec3::from_array(ray.origin) + t * Vec3::from_array(ray.direction) + n * 1e-4;
        RayInput {
            origin: o.to_array(),
            direction: self.light.to_array(),
            tmin: 0.0,
            tmax: 1e30,
        }
    }
}

/// obvhs's own structure and occlusion walk (`ray_traverse_miss` with its Möller–Trumbore
/// test), the anchor for shadow rays.
struct ObvhsScene {
    bvh: CwBvh,
    tris: Vec<obvhs::triangle::Triangle>,
}

impl ObvhsScene {
    fn new(mesh: &TriangleMesh) -> ObvhsScene {
        let tris = crate::obvhs_triangles(mesh);
        let bvh = obvhs::cwbvh::builder::build_cwbvh_from_tris(
            &tris,
            dxr_scene::BuildOptions::default().quality.params(),
            &mut Duration::ZERO.clone(),
        );
        ObvhsScene { bvh, tris }
    }

    fn occluded(&self, r: &RayInput) -> bool {
        let ray = obvhs::ray::Ray::new(
            Vec3A::from_array(r.origin),
            Vec3A::from_array(r.direction),
            r.tmin,
            r.tmax,
        );
        !self.bvh.ray_traverse_miss(ray, |ray, id| {
            self.tris[self.bvh.primitive_indices[id] as usize].intersect(ray)
        })
    }
}

/// The shadow rays of the Lambert + shadow frame (from every lit primary hit, as the
/// hand-written renderer builds them), in tile order.
fn shadow_rays(s: &Scene) -> Vec<RayInput> {
    let mut out = Vec::new();
    for (x0, y0) in tiles() {
        for y in y0..(y0 + TILE).min(SIZE) {
            for x in x0..(x0 + TILE).min(SIZE) {
                let ray = primary(s, x, y);
                let Some(h) = s.accel.closest_hit(&ray) else {
                    continue;
                };
                let n = s.facing_normal(&ray, h.primitive);
                if n.dot(s.light) > 0.0 {
                    out.push(s.shadow_ray(&ray, h.t, n));
                }
            }
        }
    }
    out
}

/// Times `occluded` over `rays` in chunks of a tile's size on `threads` threads, once; returns
/// the time and how many rays were occluded.
fn time_occlusion(
    pool: &rayon::ThreadPool,
    rays: &[RayInput],
    occluded: impl Fn(&RayInput) -> bool + Sync,
) -> (Duration, usize) {
    let start = Instant::now();
    let count = pool.install(|| {
        rays.par_chunks((TILE * TILE) as usize)
            .map(|c| c.iter().filter(|r| occluded(r)).count())
            .sum()
    });
    (start.elapsed(), count)
}

/// Times TraceRay's packet path (`Tlas::nearest_triangles_packet`, nearest or `first` hits)
/// over `rays`, 8 consecutive rays at a time, in chunks of a tile's size on `threads` threads,
/// once; returns the time and how many rays hit.
fn time_packets(
    pool: &rayon::ThreadPool,
    tlas: &dxr_scene::Tlas,
    rays: &[RayInput],
    first: bool,
) -> (Duration, usize) {
    let start = Instant::now();
    let hits = pool.install(|| {
        rays.par_chunks((TILE * TILE) as usize)
            .map(|c| {
                let mut out = [None; 8];
                c.chunks(8)
                    .map(|p| {
                        tlas.nearest_triangles_packet(p, 0xFF, first, &mut out);
                        out[..p.len()].iter().filter(|h| h.is_some()).count()
                    })
                    .sum::<usize>()
            })
            .sum()
    });
    (start.elapsed(), hits)
}

/// The hand-written renderer (`shade`: Lambert, with `shadow` rays), or with `shade` false the
/// traversal alone; returns the image (rgb) and the time.
fn native(s: &Scene, threads: usize, shade: bool, shadow: bool) -> (Vec<[f32; 3]>, Duration) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool");
    let tiles = tiles();
    let start = Instant::now();
    let rows: Vec<Vec<(u32, [f32; 3])>> = pool.install(|| {
        tiles
            .par_iter()
            .map(|&(x0, y0)| {
                let mut px = Vec::with_capacity((TILE * TILE) as usize);
                for y in y0..(y0 + TILE).min(SIZE) {
                    for x in x0..(x0 + TILE).min(SIZE) {
                        let ray = primary(s, x, y);
                        let hit = s.accel.closest_hit(&ray);
                        let c = match (hit, shade) {
                            (None, _) => [0.05, 0.06, 0.09],
                            (Some(h), false) => {
                                if shadow {
                                    let d = Vec3::from_array(ray.direction);
                                    let o = Vec3::from_array(ray.origin) + h.t * d;
                                    let sr = RayInput {
                                        origin: o.to_array(),
                                        direction: s.light.to_array(),
                                        tmin: 1e-4,
                                        tmax: 1e30,
                                    };
                                    let v = s.accel.occluded(&sr) as u32 as f32;
                                    [v, 0.0, 0.0]
                                } else {
                                    [h.t, 0.0, 0.0]
                                }
                            }
                            (Some(h), true) => {
                                let n = s.facing_normal(&ray, h.primitive);
                                let mut lambert = n.dot(s.light).clamp(0.0, 1.0);
                                if shadow
                                    && lambert > 0.0
                                    && s.accel.occluded(&s.shadow_ray(&ray, h.t, n))
                                {
                                    lambert = 0.0;
                                }
                                (s.albedo * (s.ambient + (1.0 - s.ambient) * lambert)).to_array()
                            }
                        };
                        px.push((y * SIZE + x, c));
                    }
                }
                px
            })
            .collect()
    });
    let t = start.elapsed();
    let mut out = vec![[0.0f32; 3]; (SIZE * SIZE) as usize];
    for r in rows {
        for (i, c) in r {
            out[i as usize] = c;
        }
    }
    (out, t)
}

/// The least disturbed of the runs: on a shared machine, noise only ever adds time.
fn fastest(v: Vec<Duration>) -> Duration {
    v.into_iter().min().expect("at least one run")
}

/// Runs the scenes whose names are in `only` (all when empty).
pub fn run(thread_counts: &[usize], only: &[String]) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../samples/lambert");
    let meshes = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/meshes");
    let lambert = std::fs::read_to_string(root.join("lambert.hlsl")).expect("the sample shader");
    println!("dxr-bench scenes: samples/lambert at {SIZE}x{SIZE}, one primary ray per pixel, fastest of {RUNS} interleaved runs; ratios are dxr-run / other throughput");
    for (name, file) in [
        ("bunny", "stanford-bunny.obj"),
        ("kitchen", "kitchen.obj"),
        ("dragon", "dragon_vrip.ply.gz"),
    ] {
        if !only.is_empty() && !only.iter().any(|o| o == name) {
            continue;
        }
        let path = meshes.join(file);
        if !path.is_file() {
            println!("{name}: skipped ({} not found)", path.display());
            continue;
        }
        let mut run = load(&root).expect("the sample loads");
        let rel = format!("../../../shared/data/meshes/{file}");
        run.apply_sets(&[format!("scene.file=\"{rel}\"")])
            .expect("the mesh path");
        // The load the CLI's "mesh load" phase does (the first of a process is slower: its
        // memory is fresh), fastest of a few.
        let loads: Vec<(Duration, TriangleMesh)> = (0..3)
            .map(|_| {
                let start = Instant::now();
                let m = dxr_driver::scene_mesh(&run).expect("the mesh loads");
                (start.elapsed(), m)
            })
            .collect();
        let first_load = loads[0].0;
        let load_time = fastest(loads.iter().map(|l| l.0).collect());
        let mesh = loads.into_iter().next().expect("loaded").1;
        let bytes = std::fs::metadata(&path).map_or(0, |m| m.len());
        let accel = AccelerationStructure::from_mesh(&mesh).expect("the BVH builds");
        let mut cam = run
            .spec
            .camera
            .clone()
            .unwrap_or_else(dxr_driver::default_camera);
        if cam.auto {
            if let Some((lo, hi)) = accel.tlas().bounds() {
                dxr_driver::frame(&mut cam, Vec3::from_array(lo), Vec3::from_array(hi), 1.0);
            }
        }
        let cb = |k: &str| -> Vec<f32> {
            run.spec
                .cbuffer
                .get(k)
                .and_then(|v| v.as_array())
                .map(|a| {
                    a.iter()
                        .filter_map(|x| x.as_float())
                        .map(|x| x as f32)
                        .collect()
                })
                .unwrap_or_default()
        };
        let (l, a) = (cb("lightDir"), cb("albedo"));
        let ambient = run
            .spec
            .cbuffer
            .get("ambient")
            .and_then(|v| v.as_float())
            .unwrap_or(0.15) as f32;
        let scene = Scene {
            basis: camera_basis(&cam, 1.0),
            pos: Vec3::from_array(cam.position),
            light: Vec3::new(l[0], l[1], l[2]).normalize(),
            albedo: Vec3::new(a[0], a[1], a[2]),
            ambient,
            mesh,
            accel,
        };
        println!("{name}: {} triangles", scene.mesh.indices.len());
        // The baseline for OBJ files: tobj, which read them before (same options).
        let tobj_time = file.ends_with(".obj").then(|| {
            let opts = tobj::LoadOptions {
                triangulate: true,
                single_index: true,
                ..Default::default()
            };
            fastest(
                (0..3)
                    .map(|_| {
                        let start = Instant::now();
                        let (models, _) = tobj::load_obj(&path, &opts).expect("tobj reads it");
                        std::hint::black_box(models);
                        start.elapsed()
                    })
                    .collect(),
            )
        });
        println!(
            "  {:<16} {:7.1} ms fastest of 3 ({:.0} MB/s of the {:.1} MB file, {:.1} M triangles/s; the first {:.1} ms){}",
            "mesh load",
            load_time.as_secs_f64() * 1e3,
            bytes as f64 / 1e6 / load_time.as_secs_f64(),
            bytes as f64 / 1e6,
            scene.mesh.indices.len() as f64 / 1e6 / load_time.as_secs_f64(),
            first_load.as_secs_f64() * 1e3,
            tobj_time.map_or(String::new(), |t| format!(
                " | tobj {:7.1} ms, ratio {:.2}",
                t.as_secs_f64() * 1e3,
                t.as_secs_f64() / load_time.as_secs_f64()
            )),
        );
        for shadow in [false, true] {
            let mut r = run.clone();
            if shadow {
                r.shader_text = shadow_shader(&lambert);
                r.apply_sets(&["pipeline.max_recursion_depth=2".into()])
                    .expect("the recursion depth");
            }
            for &threads in thread_counts {
                let opts = RenderOptions {
                    width: Some(SIZE),
                    height: Some(SIZE),
                    threads: Some(threads),
                    ..Default::default()
                };
                // The three are interleaved, so that a slow phase of the machine slows each.
                let (mut jit, mut hand, mut trav) = (Vec::new(), Vec::new(), Vec::new());
                let mut visitor = Vec::new();
                let mut single = Vec::new();
                let mut image = None;
                let mut hand_image = Vec::new();
                let visitor_opts = RenderOptions {
                    visitor_traversal: true,
                    ..opts.clone()
                };
                let single_opts = RenderOptions {
                    no_packets: true,
                    ..opts.clone()
                };
                for _ in 0..RUNS {
                    let out = render(&r, &opts).expect("renders");
                    jit.push(out.timings.dispatch);
                    assert_eq!(out.stats.opaque_rays, out.stats.rays, "every ray is opaque");
                    image = out.image;
                    let out = render(&r, &visitor_opts).expect("renders");
                    visitor.push(out.timings.dispatch);
                    assert_eq!(Some(&out.image), Some(&image), "the paths agree");
                    let out = render(&r, &single_opts).expect("renders");
                    single.push(out.timings.dispatch);
                    assert_eq!(Some(&out.image), Some(&image), "packets change nothing");
                    let (img, t) = native(&scene, threads, true, shadow);
                    hand.push(t);
                    hand_image = img;
                    trav.push(native(&scene, threads, false, shadow).1);
                }
                let image = image.expect("an image");
                let differ = (0..SIZE * SIZE)
                    .filter(|i| {
                        let got = image.texel_f32(i % SIZE, i / SIZE);
                        let want = hand_image[*i as usize];
                        (0..3).any(|c| (got[c] - want[c]).abs() > 1e-5)
                    })
                    .count();
                let (j, h, t) = (fastest(jit), fastest(hand), fastest(trav));
                let v = fastest(visitor);
                let one = fastest(single);
                let ns = |d: Duration| d.as_secs_f64() * 1e9 / (SIZE * SIZE) as f64;
                println!(
                    "  {:<16} {threads} thr: dxr-run {:7.1} ms ({:6.0} ns/px; one ray at a time {:7.1} ms, packets {:.2}x; visitor path {:7.1} ms, {:.2}x) | hand-written {:7.1} ms, ratio {:.2} | traversal alone {:7.1} ms, ratio {:.2} | {differ} px differ",
                    if shadow { "lambert+shadow" } else { "lambert" },
                    j.as_secs_f64() * 1e3,
                    ns(j),
                    one.as_secs_f64() * 1e3,
                    one.as_secs_f64() / j.as_secs_f64(),
                    v.as_secs_f64() * 1e3,
                    v.as_secs_f64() / j.as_secs_f64(),
                    h.as_secs_f64() * 1e3,
                    h.as_secs_f64() / j.as_secs_f64(),
                    t.as_secs_f64() * 1e3,
                    t.as_secs_f64() / j.as_secs_f64(),
                );
            }
        }
        let rays = shadow_rays(&scene);
        let theirs = ObvhsScene::new(&scene.mesh);
        for &threads in thread_counts {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a thread pool");
            let (mut a, mut b, mut c) = (Vec::new(), Vec::new(), Vec::new());
            let (mut n_ours, mut n_obvhs, mut n_packets) = (0, 0, 0);
            let tlas = scene.accel.tlas();
            for _ in 0..RUNS {
                let (t, n) = time_occlusion(&pool, &rays, |r| scene.accel.occluded(r));
                a.push(t);
                n_ours = n;
                let (t, n) = time_occlusion(&pool, &rays, |r| theirs.occluded(r));
                b.push(t);
                n_obvhs = n;
                // TraceRay's packet path: 8 consecutive shadow rays at a time.
                let (t, n) = time_packets(&pool, tlas, &rays, true);
                c.push(t);
                n_packets = n;
            }
            let (ours, obvhs, packets) = (fastest(a), fastest(b), fastest(c));
            let ns = |d: Duration| d.as_secs_f64() * 1e9 / rays.len().max(1) as f64;
            println!(
                "  {:<16} {threads} thr: {} rays, ours {:6.0} ns/ray ({n_ours} occluded), in 8-ray packets {:6.0} ns/ray ({n_packets} occluded) | obvhs ray_traverse_miss {:6.0} ns/ray ({n_obvhs} occluded), ratio {:.2}, packets {:.2}",
                "shadow walk",
                rays.len(),
                ns(ours),
                ns(packets),
                ns(obvhs),
                obvhs.as_secs_f64() / ours.as_secs_f64(),
                obvhs.as_secs_f64() / packets.as_secs_f64(),
            );
        }
        packet_walk(&scene, thread_counts);
        #[cfg(feature = "embree")]
        embree_anchor(&scene, &rays, thread_counts);
        #[cfg(not(feature = "embree"))]
        println!("  embree: not built (`--features embree`, with Debian's libembree-dev)");
    }
}

/// The primary rays of 2×4-pixel blocks as 8-ray packets (`TriangleBlas::closest_hits_packet`)
/// against the same rays one by one (`TriangleBlas::closest_hit`), on the same BVH.
fn packet_walk(s: &Scene, thread_counts: &[usize]) {
    let blas = dxr_scene::TriangleBlas::build(&s.mesh).expect("the BVH builds");
    let rays = primary_blocks(s, 4, 2);
    for &threads in thread_counts {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let (mut single_hits, mut packet_hits, mut walked) = (0, 0, 0);
        for _ in 0..RUNS {
            let (t, n) = time_occlusion(&pool, &rays, |r| blas.closest_hit(r).is_some());
            a.push(t);
            single_hits = n;
            let start = Instant::now();
            (packet_hits, walked) = pool.install(|| {
                rays.par_chunks((TILE * TILE) as usize)
                    .map(|c| {
                        let (mut hits, mut walked) = (0, 0);
                        let mut out = [None; 8];
                        for p in c.chunks(8) {
                            walked += blas.closest_hits_packet(p, &mut out) as usize;
                            hits += out[..p.len()].iter().filter(|h| h.is_some()).count();
                        }
                        (hits, walked)
                    })
                    .reduce(|| (0, 0), |x, y| (x.0 + y.0, x.1 + y.1))
            });
            b.push(start.elapsed());
        }
        let (single, packet) = (fastest(a), fastest(b));
        let ns = |d: Duration| d.as_secs_f64() * 1e9 / rays.len() as f64;
        println!(
            "  {:<16} {threads} thr: single rays {:6.0} ns/ray ({single_hits} hit) | 8-ray packets {:6.0} ns/ray ({packet_hits} hit, {walked} of {} packets walked as one), packet / single {:.2}",
            "packet walk",
            ns(single),
            ns(packet),
            rays.len() / 8,
            single.as_secs_f64() / packet.as_secs_f64(),
        );
    }
}

/// The primary rays in `w × h`-pixel blocks (each `w · h` in a row are one packet), the blocks
/// in tile order; `w` and `h` divide the tile.
fn primary_blocks(s: &Scene, w: u32, h: u32) -> Vec<RayInput> {
    let mut out = Vec::with_capacity((SIZE * SIZE) as usize);
    for (x0, y0) in tiles() {
        for by in (y0..(y0 + TILE).min(SIZE)).step_by(h as usize) {
            for bx in (x0..(x0 + TILE).min(SIZE)).step_by(w as usize) {
                for y in by..by + h {
                    for x in bx..bx + w {
                        out.push(primary(s, x, y));
                    }
                }
            }
        }
    }
    out
}

/// Embree 3 in the same run: its MEDIUM build against ours, and the primary and shadow rays
/// through `rtcIntersect1`, `rtcIntersect16` and `rtcOccluded1` against our walk alone.
#[cfg(feature = "embree")]
fn embree_anchor(s: &Scene, shadow: &[RayInput], thread_counts: &[usize]) {
    use crate::embree::Embree;
    const BUILDS: usize = 5;
    let primary = primary_blocks(s, 4, 4);
    let per_ray = |d: Duration, n: usize| d.as_secs_f64() * 1e9 / n.max(1) as f64;
    for &threads in thread_counts {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        // The build runs on the pool's threads, as a render's does on its own. Ours and
        // Embree's alternate, so that a slow phase of the machine slows both; the fastest
        // of each, ours with where its time went.
        let mut ours = Vec::new();
        let mut builds = Vec::new();
        let mut embree = None;
        for _ in 0..BUILDS {
            ours.push(pool.install(|| {
                let start = Instant::now();
                let a = AccelerationStructure::from_mesh(&s.mesh).expect("the BVH builds");
                (start.elapsed(), a.tlas().build_phases())
            }));
            // The last structure is kept for the rays below; the others are dropped first.
            drop(embree.take());
            match Embree::new(&s.mesh, threads) {
                Ok(e) => {
                    builds.push(e.build);
                    embree = Some(e);
                }
                Err(e) => {
                    println!("  embree: {e}");
                    return;
                }
            }
        }
        let (ours_build, phases) = ours.into_iter().min_by_key(|b| b.0).expect("builds");
        let embree = embree.expect("built");
        let theirs_build = fastest(builds);
        let ms = |d: Duration| d.as_secs_f64() * 1e3;
        println!(
            "  {:<16} {threads} thr: ours {:7.1} ms (prepare {:.1}, ploc {:.1}, reinsertion {:.1}, wide nodes {:.1}, leaf triangles {:.1}) | embree MEDIUM {:7.1} ms, ours / embree {:.2}",
            "bvh build",
            ms(ours_build),
            ms(phases.prepare),
            ms(phases.ploc),
            ms(phases.reinsertion),
            ms(phases.wide),
            ms(phases.leaves),
            ms(theirs_build),
            ours_build.as_secs_f64() / theirs_build.as_secs_f64(),
        );
        let (mut a, mut b, mut c, mut p) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let (mut hits, mut hits1, mut hits16, mut hits8) = (0, 0, 0, 0);
        let mut differ = 0;
        for _ in 0..RUNS {
            let (t, n) = time_occlusion(&pool, &primary, |r| s.accel.closest_hit(r).is_some());
            a.push(t);
            hits = n;
            let (t, n) = time_occlusion(&pool, &primary, |r| embree.closest_t(r).is_some());
            b.push(t);
            hits1 = n;
            let start = Instant::now();
            hits16 = pool.install(|| {
                primary
                    .par_chunks((TILE * TILE) as usize)
                    .map(|c| c.chunks(16).map(|p| embree.closest_16(p)).sum::<usize>())
                    .sum()
            });
            c.push(start.elapsed());
            // TraceRay's packet path: 8 rays (half a 4×4 block) at a time.
            let (t, n) = time_packets(&pool, s.accel.tlas(), &primary, false);
            p.push(t);
            hits8 = n;
        }
        // Where both hit, the distances agree to a few ulps; count the rays where they do not.
        for r in &primary {
            match (s.accel.closest_hit(r).map(|h| h.t), embree.closest_t(r)) {
                (Some(x), Some(y)) if (x - y).abs() <= 1e-4 * x.abs().max(1.0) => {}
                (None, None) => {}
                _ => differ += 1,
            }
        }
        let (ours, one, sixteen, eight) = (fastest(a), fastest(b), fastest(c), fastest(p));
        let n = primary.len();
        println!(
            "  {:<16} {threads} thr: ours {:6.0} ns/ray ({hits} hit), in 8-ray packets {:6.0} ns/ray ({hits8} hit) | rtcIntersect1 {:6.0} ns/ray ({hits1} hit), ratio {:.2}, packets {:.2} | rtcIntersect16 {:6.0} ns/ray ({hits16} hit), ratio {:.2}, packets {:.2} | {differ} rays differ",
            "primary walk",
            per_ray(ours, n),
            per_ray(eight, n),
            per_ray(one, n),
            one.as_secs_f64() / ours.as_secs_f64(),
            one.as_secs_f64() / eight.as_secs_f64(),
            per_ray(sixteen, n),
            sixteen.as_secs_f64() / ours.as_secs_f64(),
            sixteen.as_secs_f64() / eight.as_secs_f64(),
        );
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let (mut n_ours, mut n_theirs) = (0, 0);
        for _ in 0..RUNS {
            let (t, n) = time_occlusion(&pool, shadow, |r| s.accel.occluded(r));
            a.push(t);
            n_ours = n;
            let (t, n) = time_occlusion(&pool, shadow, |r| embree.occluded(r));
            b.push(t);
            n_theirs = n;
        }
        let (ours, theirs) = (fastest(a), fastest(b));
        println!(
            "  {:<16} {threads} thr: ours {:6.0} ns/ray ({n_ours} occluded) | rtcOccluded1 {:6.0} ns/ray ({n_theirs} occluded), ratio {:.2}",
            "shadow walk",
            per_ray(ours, shadow.len()),
            per_ray(theirs, shadow.len()),
            theirs.as_secs_f64() / ours.as_secs_f64(),
        );
    }
}
