//! `dxr-bench accuracy`: what each accuracy setting costs in time and what it gets wrong, in one
//! run. Primary rays over a mesh (the shared bunny, or an icosphere built here when it is
//! absent) give time per ray and the error against the f64 reference; the stress scenes of
//! `dxr_scene::stress` give leaks and double hits. The baseline is the walk this project used
//! before its own traversal: obvhs's `ray_traverse_dynamic` with the f32 watertight test that
//! recomputed exactly-zero edge functions in f64 (kept here, not in the library).

use dxr_scene::stress::{self, HardRay, Rng, Tally};
use dxr_scene::{BuildOptions, BvhQuality, RayInput, TriangleBlas, TriangleMesh, TriangleTest};
use glam::{Vec3, Vec3A};
use obvhs::cwbvh::CwBvh;
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// One row's configuration.
#[derive(Clone, Copy)]
enum Config {
    /// obvhs traversal + the old f32 test.
    Before,
    /// Our traversal with a test and a build quality.
    Ours(TriangleTest, BvhQuality),
}

impl Config {
    fn label(self) -> String {
        match self {
            Config::Before => "before: obvhs walk + f32 test".into(),
            Config::Ours(t, q) => format!("{} test, {} BVH", t.name(), q.name()),
        }
    }
}

/// A mesh built for one setting: our structure, or obvhs's for the "before" walk.
enum Built {
    Ours(TriangleBlas, Duration),
    Before {
        bvh: CwBvh,
        tris: Vec<[Vec3A; 3]>,
        build: Duration,
    },
}

impl Built {
    fn build_time(&self) -> Duration {
        match self {
            Built::Ours(_, t) | Built::Before { build: t, .. } => *t,
        }
    }
}

fn build(mesh: &TriangleMesh, config: Config) -> Built {
    let t0 = Instant::now();
    match config {
        Config::Ours(test, quality) => {
            let ours = TriangleBlas::build_with(mesh, &BuildOptions { quality, test }).unwrap();
            Built::Ours(ours, t0.elapsed())
        }
        Config::Before => {
            let tris: Vec<[Vec3A; 3]> = mesh
                .indices
                .iter()
                .map(|t| t.map(|i| Vec3A::from_array(mesh.positions[i as usize])))
                .collect();
            let otris = crate::obvhs_triangles(mesh);
            let bvh = obvhs::cwbvh::builder::build_cwbvh_from_tris(
                &otris,
                obvhs::BvhBuildParams::medium_build(),
                &mut Duration::ZERO.clone(),
            );
            Built::Before {
                bvh,
                tris,
                build: t0.elapsed(),
            }
        }
    }
}

/// The test as it was: f32 edge functions, recomputed in f64 only when one is exactly 0.
fn old_test(o: Vec3A, d: Vec3A, tmin: f32, tmax: f32, v: &[Vec3A; 3]) -> Option<(f32, bool)> {
    let ad = d.abs();
    let kz = if ad.x > ad.y {
        if ad.x > ad.z {
            0
        } else {
            2
        }
    } else if ad.y > ad.z {
        1
    } else {
        2
    };
    let mut kx = (kz + 1) % 3;
    let mut ky = (kx + 1) % 3;
    if d[kz] < 0.0 {
        std::mem::swap(&mut kx, &mut ky);
    }
    let (sx, sy, sz) = (d[kx] / d[kz], d[ky] / d[kz], 1.0 / d[kz]);
    let (a, b, c) = (v[0] - o, v[1] - o, v[2] - o);
    let (ax, ay) = (a[kx] - sx * a[kz], a[ky] - sy * a[kz]);
    let (bx, by) = (b[kx] - sx * b[kz], b[ky] - sy * b[kz]);
    let (cx, cy) = (c[kx] - sx * c[kz], c[ky] - sy * c[kz]);
    let mut u = cx * by - cy * bx;
    let mut vv = ax * cy - ay * cx;
    let mut w = bx * ay - by * ax;
    if u == 0.0 || vv == 0.0 || w == 0.0 {
        let f = |x: f32| x as f64;
        u = (f(cx) * f(by) - f(cy) * f(bx)) as f32;
        vv = (f(ax) * f(cy) - f(ay) * f(cx)) as f32;
        w = (f(bx) * f(ay) - f(by) * f(ax)) as f32;
    }
    if (u < 0.0 || vv < 0.0 || w < 0.0) && (u > 0.0 || vv > 0.0 || w > 0.0) {
        return None;
    }
    let det = u + vv + w;
    if det == 0.0 {
        return None;
    }
    let t = (u * sz * a[kz] + vv * sz * b[kz] + w * sz * c[kz]) / det;
    if !(t > tmin && t < tmax) {
        return None;
    }
    let facing = (v[1] - v[0]).cross(v[2] - v[0]).dot(d);
    (facing != 0.0).then_some((t, facing < 0.0))
}

/// Every hit along the ray through obvhs's walk (the extent never shrinks).
fn before_crossings(bvh: &CwBvh, tris: &[[Vec3A; 3]], r: &RayInput) -> stress::Crossings {
    let o = Vec3A::from_array(r.origin);
    let d = Vec3A::from_array(r.direction) + Vec3A::ZERO;
    let ray = obvhs::ray::Ray::new(o, d, r.tmin, r.tmax);
    let mut state = bvh.new_ray_traversal(ray);
    let mut hit = obvhs::ray::RayHit::none();
    let mut c = stress::Crossings::default();
    while bvh.ray_traverse_dynamic(&mut state, &mut hit, |_, id| {
        let tri = &tris[bvh.primitive_indices[id] as usize];
        if let Some((_, front)) = old_test(o, d, r.tmin, r.tmax, tri) {
            if front {
                c.front += 1;
            } else {
                c.back += 1;
            }
        }
        f32::INFINITY
    }) {}
    c
}

fn before_closest(bvh: &CwBvh, tris: &[[Vec3A; 3]], r: &RayInput) -> Option<(u32, f32)> {
    let o = Vec3A::from_array(r.origin);
    let d = Vec3A::from_array(r.direction) + Vec3A::ZERO;
    let ray = obvhs::ray::Ray::new(o, d, r.tmin, r.tmax);
    let mut hit = obvhs::ray::RayHit::none();
    let mut best = None;
    bvh.ray_traverse(ray, &mut hit, |ray, id| {
        let p = bvh.primitive_indices[id];
        match old_test(o, d, r.tmin, ray.tmax, &tris[p as usize]) {
            Some((t, _)) => {
                best = Some((p, t));
                t
            }
            None => f32::INFINITY,
        }
    });
    best
}

fn closest(b: &Built, r: &RayInput) -> Option<(u32, f32)> {
    match b {
        Built::Before { bvh, tris, .. } => before_closest(bvh, tris, r),
        Built::Ours(ours, _) => ours.closest_hit(r).map(|h| (h.primitive, h.t)),
    }
}

fn crossings(b: &Built, r: &RayInput) -> stress::Crossings {
    match b {
        Built::Before { bvh, tris, .. } => before_crossings(bvh, tris, r),
        Built::Ours(ours, _) => stress::crossings(ours, r),
    }
}

/// Camera rays over the mesh's bounding box, `side × side`, looking at it from the front.
fn camera_rays(mesh: &TriangleMesh, side: u32) -> Vec<RayInput> {
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for p in &mesh.positions {
        lo = lo.min(Vec3::from_array(*p));
        hi = hi.max(Vec3::from_array(*p));
    }
    let c = (lo + hi) * 0.5;
    let r = (hi - lo).length() * 0.5;
    let eye = c + Vec3::new(0.3, 0.2, 1.0).normalize() * r * 2.5;
    let w = (c - eye).normalize();
    let u = w.cross(Vec3::Y).normalize();
    let v = u.cross(w);
    (0..side * side)
        .map(|i| {
            let (x, y) = (i % side, i / side);
            let s = (x as f32 + 0.5) / side as f32 * 2.0 - 1.0;
            let t = 1.0 - (y as f32 + 0.5) / side as f32 * 2.0;
            let d = (w + 0.45 * (s * u + t * v)).normalize();
            RayInput {
                origin: eye.to_array(),
                direction: d.to_array(),
                tmin: 0.0,
                tmax: f32::INFINITY,
            }
        })
        .collect()
}

fn ulps(a: f32, b: f32) -> u32 {
    (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs() as u32
}

/// Lambert shading of a hit with a fixed light, 0 for a miss.
fn shade(mesh: &TriangleMesh, hit: Option<(u32, f32)>) -> f32 {
    let Some((p, _)) = hit else { return 0.0 };
    let v = mesh.indices[p as usize].map(|i| Vec3::from_array(mesh.positions[i as usize]));
    let n = (v[1] - v[0]).cross(v[2] - v[0]).normalize_or_zero();
    n.dot(Vec3::new(0.4, 0.8, 0.45).normalize()).abs()
}

fn stress_rays(total: usize) -> Vec<(usize, HardRay)> {
    let per = total / 6;
    let mut rng = Rng::new(42);
    let mut out = Vec::with_capacity(total);
    let mut add =
        |scene: usize, rays: Vec<HardRay>| out.extend(rays.into_iter().map(|r| (scene, r)));
    add(0, stress::cube_rays(8, 1.0, [0.0; 3], per, 1.0, &mut rng));
    add(
        1,
        stress::cube_rays(8, 1.0, [1e5, -1e5, 1e5], per, 1.0, &mut rng),
    );
    add(
        0,
        stress::cube_rays(8, 1.0, [0.0; 3], per / 2, 2f32.powi(-24), &mut rng),
    );
    add(
        0,
        stress::cube_rays(8, 1.0, [0.0; 3], per / 2, 2f32.powi(24), &mut rng),
    );
    for e in 1..=8 {
        add(
            0,
            stress::grazing_rays(8, 1.0, [0.0; 3], 10f64.powi(-e), per / 8, &mut rng),
        );
    }
    let ico = stress::icosphere(5, 1.0, [0.0; 3]);
    add(
        2,
        stress::convex_vertex_rays(&ico, [0.0; 3], 0.5, per, &mut rng),
    );
    let torus = stress::torus(2.0, 0.7, 256, 128, [0.0; 3]);
    add(
        3,
        stress::closed_vertex_rays(&torus, [0.0; 3], 6.0, per, &mut rng),
    );
    out
}

const MATH_SHADER: &str = r#"
RWStructuredBuffer<float4> Out;
static const uint N = 1048576;
float4 spread(float x) { return float4(x, -x, x * 0.5, x * 0.25); }
float4 spreadPos(float x) { return float4(x, x * 2.0, x * 0.5, x * 0.25); }
[numthreads(64, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    uint i = id.x;
    float u = (i + 0.5) / N;
    float a = -314.15926 + 628.31853 * u;
    float x = -80.0 + 160.0 * u;
    float l = asfloat(0x00800000 + i * 2024);
    float b = 0.001 + 9.999 * u, y = -10.0 + 20.0 * frac(u * 37.0);
    Out[i * 5 + 0] = sin(spread(a));
    Out[i * 5 + 1] = cos(spread(a));
    Out[i * 5 + 2] = exp(spread(x));
    Out[i * 5 + 3] = log(spreadPos(l));
    Out[i * 5 + 4] = pow(spreadPos(b), float4(y, -y, y * 0.5, y));
}
"#;

/// The math modes: time per thread of a shader computing sin, cos, exp, log and pow of float4
/// values (2^20 threads, 4 lanes each), and the largest errors against f64 over all lanes.
fn math_table(threads: usize) {
    use dxr_driver::MathMode;
    let dir = std::env::temp_dir().join(format!("dxr-bench-math-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let path = dir.join("math.hlsl");
    std::fs::write(&path, MATH_SHADER).expect("writes");
    let run = dxr_driver::load(&path).expect("loads");
    let n = 1usize << 20;
    let modes = [MathMode::Dxc, MathMode::Precise, MathMode::Fast];
    let mut best = [Duration::MAX; 3];
    let mut outputs = vec![Vec::new(); 3];
    for _ in 0..7 {
        for (k, mode) in modes.iter().enumerate() {
            let opts = dxr_driver::RenderOptions {
                threads: Some(threads),
                dispatch: Some([(n / 64) as u32, 1, 1]),
                buffer_counts: vec![("Out".into(), 5 * n as u32)],
                math: Some(*mode),
                ..Default::default()
            };
            let r = dxr_driver::render(&run, &opts).expect("dispatches");
            best[k] = best[k].min(r.timings.dispatch);
            outputs[k] = r.buffers[0].words.clone();
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    println!(
        "dxr-bench accuracy: math modes, 2^20 threads each computing sin, cos, exp, log, pow of a float4, {threads} threads, fastest of 7 interleaved"
    );
    println!("| math | ns/thread | time vs dxc | sin/cos max abs error | exp max rel error | log max rel error | pow max rel error |");
    println!("|---|---|---|---|---|---|---|");
    let spread = |x: f32| [x, -x, x * 0.5, x * 0.25];
    let spread_pos = |x: f32| [x, x * 2.0, x * 0.5, x * 0.25];
    for (k, mode) in modes.iter().enumerate() {
        let o: Vec<f32> = outputs[k].iter().map(|w| f32::from_bits(*w)).collect();
        let (mut es, mut ee, mut el, mut ep) = (0f64, 0f64, 0f64, 0f64);
        let rel = |g: f32, w: f64| ((g as f64 - w) / w.abs().max(f32::MIN_POSITIVE as f64)).abs();
        for i in 0..n {
            let u = (i as f32 + 0.5) / n as f32;
            let a = spread(-314.15926f32 + 628.31853 * u);
            let x = spread(-80.0f32 + 160.0 * u);
            let l = spread_pos(f32::from_bits(0x0080_0000 + i as u32 * 2024));
            let b = spread_pos(0.001f32 + 9.999 * u);
            let y = -10.0f32 + 20.0 * (u * 37.0).fract();
            let ys = [y, -y, y * 0.5, y];
            let r = |f: usize, lane: usize| o[i * 20 + f * 4 + lane];
            for j in 0..4 {
                let aj = a[j] as f64;
                es = es
                    .max((r(0, j) as f64 - aj.sin()).abs())
                    .max((r(1, j) as f64 - aj.cos()).abs());
                ee = ee.max(rel(r(2, j), (x[j] as f64).exp()));
                if l[j].is_finite() {
                    el = el.max(rel(r(3, j), (l[j] as f64).ln()));
                }
                let w = (b[j] as f64).powf(ys[j] as f64);
                if w <= f32::MAX as f64 {
                    ep = ep.max(rel(r(4, j), w));
                }
            }
        }
        let ns = best[k].as_secs_f64() * 1e9 / n as f64 * threads as f64;
        let base = best[0].as_secs_f64() * 1e9 / n as f64 * threads as f64;
        println!(
            "| {} | {ns:.1} | {:.3} | {es:.2e} | {ee:.2e} | {el:.2e} | {ep:.2e} |",
            mode.name(),
            ns / base
        );
    }
}

/// Samples per pixel: the Lambert sample at 256² with `spp` = 1, 4, 16 against a 256-ray
/// reference (render time per pixel and image RMSE). Uses the shared bunny, or an icosphere
/// written as OBJ when the shared data is absent.
fn spp_table(threads: usize) {
    let sample = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../samples/lambert");
    let mut run = dxr_driver::load(&sample).expect("the Lambert sample loads");
    let dir = std::env::temp_dir().join(format!("dxr-bench-spp-{}", std::process::id()));
    let mesh_name = if dxr_driver::scene_mesh(&run).is_ok() {
        "stanford-bunny.obj".to_string()
    } else {
        std::fs::create_dir_all(&dir).expect("a temporary directory");
        let mesh = stress::icosphere(4, 1.0, [0.0; 3]);
        let mut text = String::new();
        for p in &mesh.positions {
            text += &format!("v {} {} {}\n", p[0], p[1], p[2]);
        }
        for t in &mesh.indices {
            text += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
        }
        let obj = dir.join("sphere.obj");
        std::fs::write(&obj, text).expect("writes");
        run.apply_sets(&[format!("scene.file={:?}", obj.display().to_string())])
            .expect("sets");
        println!("note: the shared bunny is absent; using an icosphere written here instead");
        "icosphere level 4".to_string()
    };
    const SIDE: u32 = 256;
    let render = |spp: u32| {
        let mut r = run.clone();
        r.apply_sets(&[format!("cbuffer.spp={spp}")]).expect("sets");
        let out = dxr_driver::render(
            &r,
            &dxr_driver::RenderOptions {
                width: Some(SIDE),
                height: Some(SIDE),
                threads: Some(threads),
                ..Default::default()
            },
        )
        .expect("renders");
        let img = out.image.expect("an image");
        let px: Vec<f32> = (0..SIDE * SIDE)
            .flat_map(|i| img.texel_f32(i % SIDE, i / SIDE)[..3].to_vec())
            .collect();
        (out.timings.dispatch, px)
    };
    let (_, reference) = render(256);
    println!(
        "dxr-bench accuracy: samples per pixel, the Lambert sample on {mesh_name} at {SIDE}x{SIDE}, {threads} threads; RMSE against 256 rays per pixel"
    );
    println!("| spp | ns/pixel | time vs 1 spp | image RMSE |");
    println!("|---|---|---|---|");
    let mut base = 0.0;
    for spp in [1u32, 4, 16] {
        let mut best = Duration::MAX;
        let mut img = Vec::new();
        for _ in 0..5 {
            let (t, px) = render(spp);
            best = best.min(t);
            img = px;
        }
        let ns = best.as_secs_f64() * 1e9 / (SIDE * SIDE) as f64 * threads as f64;
        if spp == 1 {
            base = ns;
        }
        let se: f64 = img
            .iter()
            .zip(&reference)
            .map(|(a, b)| ((a - b) as f64).powi(2))
            .sum();
        println!(
            "| {spp} | {ns:.0} | {:.2} | {:.5} |",
            ns / base,
            (se / img.len() as f64).sqrt()
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Prints the accuracy table.
pub fn run(threads: usize, stress_total: usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let bunny = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/meshes/stanford-bunny.obj");
    let (mesh, mesh_name) = match dxr_driver::mesh::load(&bunny) {
        Ok(m) => (m, "stanford-bunny.obj"),
        Err(e) => {
            println!("note: {e}; using an icosphere built here instead");
            (stress::icosphere(6, 1.0, [0.0; 3]), "icosphere level 6")
        }
    };
    const SIDE: u32 = 1024;
    let rays = camera_rays(&mesh, SIDE);
    let configs = [
        Config::Before,
        Config::Ours(TriangleTest::Watertight, BvhQuality::Medium),
        Config::Ours(TriangleTest::Watertight, BvhQuality::Fast),
        Config::Ours(TriangleTest::Watertight, BvhQuality::High),
        Config::Ours(TriangleTest::Fast, BvhQuality::Medium),
        Config::Ours(TriangleTest::Reference, BvhQuality::Medium),
    ];
    let reference_cfg = Config::Ours(TriangleTest::Reference, BvhQuality::Medium);
    let reference = build(&mesh, reference_cfg);
    let ref_hits: Vec<Option<(u32, f32)>> =
        pool.install(|| rays.par_iter().map(|r| closest(&reference, r)).collect());
    let ref_img: Vec<f32> = ref_hits.iter().map(|h| shade(&mesh, *h)).collect();

    let stress_set = stress_rays(stress_total);
    let stress_meshes = [
        stress::cube_grid(8, 1.0, [0.0; 3]),
        stress::cube_grid(8, 1.0, [1e5, -1e5, 1e5]),
        stress::icosphere(5, 1.0, [0.0; 3]),
        stress::torus(2.0, 0.7, 256, 128, [0.0; 3]),
    ];

    println!(
        "dxr-bench accuracy: {SIDE}x{SIDE} primary rays on {mesh_name} ({} triangles), {} stress rays, {threads} threads; error against the f64 reference test",
        mesh.indices.len(),
        stress_set.len()
    );
    println!(
        "| setting | build ms | ns/ray | time vs before | hit mismatches /1M | max ulp t | image RMSE | stress leaks | stress double hits | unbalanced |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    // Interleaved rounds: every setting is timed once per round, so drifts in clock speed or
    // load hit all of them alike; the fastest round counts (interference only adds time).
    let built: Vec<Built> = configs.iter().map(|c| build(&mesh, *c)).collect();
    let mut times = vec![Vec::new(); configs.len()];
    let mut all_hits: Vec<Vec<Option<(u32, f32)>>> = vec![Vec::new(); configs.len()];
    for _ in 0..11 {
        for (k, b) in built.iter().enumerate() {
            let t0 = Instant::now();
            all_hits[k] = pool.install(|| rays.par_iter().map(|r| closest(b, r)).collect());
            times[k].push(t0.elapsed());
        }
    }
    let ns_of = |k: usize| {
        let best = times[k].iter().min().expect("timed");
        best.as_secs_f64() * 1e9 / rays.len() as f64 * threads as f64
    };
    let before_ns = ns_of(0);
    for (k, cfg) in configs.into_iter().enumerate() {
        let b = &built[k];
        let hits = &all_hits[k];
        let ns = ns_of(k);
        let mut mismatches = 0u64;
        let mut max_ulp = 0u32;
        let mut se = 0.0f64;
        for (i, (h, r)) in hits.iter().zip(&ref_hits).enumerate() {
            match (h, r) {
                (Some((p, t)), Some((rp, rt))) if p == rp => max_ulp = max_ulp.max(ulps(*t, *rt)),
                (None, None) => {}
                _ => mismatches += 1,
            }
            let d = (shade(&mesh, *h) - ref_img[i]) as f64;
            se += d * d;
        }
        let rmse = (se / rays.len() as f64).sqrt();
        let stress_built: Vec<Built> = stress_meshes.iter().map(|m| build(m, cfg)).collect();
        let tally = pool.install(|| {
            stress_set
                .par_chunks(4096)
                .map(|chunk| {
                    let mut t = Tally::default();
                    for (scene, hr) in chunk {
                        t.add(crossings(&stress_built[*scene], &hr.ray), hr.expect);
                    }
                    t
                })
                .reduce(Tally::default, |mut a, b| {
                    a.merge(b);
                    a
                })
        });
        println!(
            "| {} | {:.1} | {:.1} | {:.3} | {:.1} | {} | {:.5} | {} | {} | {} |",
            cfg.label(),
            b.build_time().as_secs_f64() * 1e3,
            ns,
            ns / before_ns,
            mismatches as f64 * 1e6 / rays.len() as f64,
            max_ulp,
            rmse,
            tally.leaks,
            tally.doubles,
            tally.unbalanced
        );
    }
    println!();
    math_table(threads);
    println!();
    spp_table(threads);
}
