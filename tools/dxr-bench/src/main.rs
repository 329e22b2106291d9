//! `cargo run --release -p dxr-bench`: renders the pinhole sample at 1024×1024 with the JIT and,
//! in the same run, with a hand-written Rust version of the same three shaders over the same
//! obvhs BVH, the same tiles and the same thread count. Prints Mrays/s for both, their ratio and
//! the JIT compile time. Each figure is the median of several runs.
//!
//! Then the cost of thread-group synchronisation: a 256-thread groupshared tree reduction over
//! 4096 groups, once with `GroupMemoryBarrierWithGroupSync` (threads run as coroutines that meet
//! at each of the 9 barriers) and once with `GroupMemoryBarrier` (no sync: threads run one
//! after another; its sums are wrong, it is the baseline), in the same run. And what a
//! 1024-entry `static const` lookup table costs against computing the same values.
//!
//! `cargo run --release -p dxr-bench -- accuracy [--rays N]` prints instead the accuracy-vs-time
//! table of spec/precision.md (`accuracy.rs`); `-- scenes` the Lambert and Lambert + shadow
//! renders of the shared meshes against a hand-written renderer and the traversal alone
//! (`scenes.rs`; `-- scenes bunny` runs one); `-- hostcalls` the cost of each kind of call into
//! the runtime (`hostcalls.rs`).

mod accuracy;
#[cfg(feature = "embree")]
mod embree;
mod hostcalls;
mod reorder;
mod scenes;

use dxr_driver::{camera_basis, load, render, RenderOptions};
use dxr_scene::RayInput;
use glam::{Vec2, Vec3};
use rayon::prelude::*;
use std::path::Path;
use std::time::{Duration, Instant};

const SIZE: u32 = 1024;
const RUNS: usize = 7;
const TILE: u32 = 16;

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

/// The sample's three shaders, written in Rust: PinholeCamera, RayMiss, RayClosestHit.
fn native(
    accel: &dxr_runtime::AccelerationStructure,
    cam: &dxr_driver::runfile::CameraSpec,
    threads: usize,
) -> (Vec<[f32; 4]>, Duration) {
    let (u, v, w) = camera_basis(cam, 1.0);
    let pos = Vec3::from_array(cam.position);
    let mut out = vec![[0.0f32; 4]; (SIZE * SIZE) as usize];
    let tiles: Vec<(u32, u32)> = (0..SIZE)
        .step_by(TILE as usize)
        .flat_map(|y| (0..SIZE).step_by(TILE as usize).map(move |x| (x, y)))
        .collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let start = Instant::now();
    let rows: Vec<Vec<(u32, [f32; 4])>> = pool.install(|| {
        tiles
            .par_iter()
            .map(|&(x0, y0)| {
                let mut px = Vec::with_capacity((TILE * TILE) as usize);
                for y in y0..(y0 + TILE).min(SIZE) {
                    for x in x0..(x0 + TILE).min(SIZE) {
                        let center =
                            (Vec2::new(x as f32, y as f32) + 0.5) / Vec2::splat(SIZE as f32);
                        let ndc = Vec2::new(2.0, -2.0) * center + Vec2::new(-1.0, 1.0);
                        let dir = (ndc.x * u + ndc.y * v + w).normalize();
                        let ray = RayInput {
                            origin: pos.to_array(),
                            direction: dir.to_array(),
                            tmin: 0.0,
                            tmax: 1e38,
                        };
                        let color = match accel.closest_hit(&ray) {
                            Some(_) => [1.0, 0.0, 0.0, 1.0],
                            None => [0.0, 0.0, 1.0, 1.0],
                        };
                        px.push((y * SIZE + x, color));
                    }
                }
                px
            })
            .collect()
    });
    let t = start.elapsed();
    for r in rows {
        for (i, c) in r {
            out[i as usize] = c;
        }
    }
    (out, t)
}

const GROUP_SHADER: &str = r#"
RWStructuredBuffer<uint> Sum;
groupshared uint partial[256];
[numthreads(256, 1, 1)]
void CS(uint3 dtid : SV_DispatchThreadID, uint3 gid : SV_GroupID, uint gi : SV_GroupIndex) {
    partial[gi] = dtid.x;
    BARRIER();
    for (uint s = 128; s > 0; s >>= 1) {
        if (gi < s) {
            partial[gi] += partial[gi + s];
        }
        BARRIER();
    }
    if (gi == 0) {
        Sum[gid.x] = partial[0];
    }
}
"#;
const GROUPS: u32 = 4096;

/// Compiles `src` (written to a temporary file) and dispatches it `RUNS` times; the median
/// dispatch time and the words of buffer `out` after the last run.
fn dispatch_file(
    name: &str,
    src: &str,
    dims: [u32; 3],
    out: (&str, u32),
    threads: usize,
) -> (Duration, Vec<u32>) {
    let dir = std::env::temp_dir().join(format!("dxr-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let path = dir.join(format!("{name}.hlsl"));
    std::fs::write(&path, src).expect("writes");
    let run = load(&path).expect("the shader loads");
    let opts = RenderOptions {
        threads: Some(threads),
        dispatch: Some(dims),
        buffer_counts: vec![(out.0.into(), out.1)],
        ..Default::default()
    };
    let mut times = Vec::new();
    let mut words = Vec::new();
    for _ in 0..RUNS {
        let r = render(&run, &opts).expect("dispatches");
        times.push(r.timings.dispatch);
        words = r
            .buffers
            .iter()
            .find(|b| b.name == out.0)
            .expect("the buffer")
            .words
            .clone();
    }
    let _ = std::fs::remove_dir_all(&dir);
    (median(times), words)
}

/// Median dispatch time of the reduction with `barrier`, and whether every group's sum is right.
fn group_reduction(barrier: &str, threads: usize) -> (Duration, bool) {
    let src = GROUP_SHADER.replace("BARRIER", barrier);
    let (t, sums) = dispatch_file(barrier, &src, [GROUPS, 1, 1], ("Sum", GROUPS), threads);
    let right = sums.iter().enumerate().all(|(g, s)| {
        let g = g as u32;
        *s == (0..256).map(|t| g * 256 + t).fold(0u32, u32::wrapping_add)
    });
    (t, right)
}

/// A ray-generation shader that reads a 1024-entry `static const` table, against the same
/// shader computing the entry: the table is in the constant block, so it should cost nothing.
fn table_lookup(threads: usize) -> (Duration, Duration, bool) {
    let values: Vec<String> = (0..1024).map(|i| format!("{i}.5")).collect();
    let src = format!(
        "RWStructuredBuffer<float> Out;\nstatic const float table[1024] = {{ {} }};\n[shader(\"raygeneration\")]\nvoid RG() {{\n    uint2 i = DispatchRaysIndex().xy;\n    uint k = i.y * 1024 + i.x;\n    Out[k] = LOOKUP;\n}}\n",
        values.join(", ")
    );
    let n = 1024 * 1024;
    let (table, a) = dispatch_file(
        "table",
        &src.replace("LOOKUP", "table[k & 1023]"),
        [1024, 1024, 1],
        ("Out", n),
        threads,
    );
    let (computed, b) = dispatch_file(
        "computed",
        &src.replace("LOOKUP", "(float)(k & 1023) + 0.5"),
        [1024, 1024, 1],
        ("Out", n),
        threads,
    );
    (table, computed, a == b)
}

/// A mesh's triangles as obvhs builds and tests them (for the baselines over obvhs's own walk).
fn obvhs_triangles(mesh: &dxr_scene::TriangleMesh) -> Vec<obvhs::triangle::Triangle> {
    mesh.indices
        .iter()
        .map(|t| {
            let [v0, v1, v2] = t.map(|i| glam::Vec3A::from_array(mesh.positions[i as usize]));
            obvhs::triangle::Triangle { v0, v1, v2 }
        })
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("accuracy") {
        let threads = std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1);
        let rays = args
            .iter()
            .position(|a| a == "--rays")
            .and_then(|i| args.get(i + 1))
            .map(|n| n.parse().expect("--rays takes a number"))
            .unwrap_or(10_000_000);
        accuracy::run(threads, rays);
        return;
    }
    if args.first().map(String::as_str) == Some("hostcalls") {
        hostcalls::run();
        return;
    }
    if args.first().map(String::as_str) == Some("reorder") {
        reorder::run(&[1, 2]);
        return;
    }
    if args.first().map(String::as_str) == Some("scenes") {
        scenes::run(&[1, 2], &args[1..]);
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../samples/pinhole");
    let run = load(&root).expect("the sample loads");
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let opts = RenderOptions {
        width: Some(SIZE),
        height: Some(SIZE),
        threads: Some(threads),
        ..Default::default()
    };

    // JIT compile time alone (parse + check + Cranelift), median of several compiles.
    let mut compile = Vec::new();
    let mut jit_only = Vec::new();
    for _ in 0..RUNS {
        let t = Instant::now();
        let (lib, _) =
            dxr_driver::compile_run(&run, dxr_compiler::OptLevel::Speed).expect("compiles");
        compile.push(t.elapsed());
        jit_only.push(lib.timings.jit);
    }

    let mut jit_times = Vec::new();
    let mut jit_image = None;
    for _ in 0..RUNS {
        let r = render(&run, &opts).expect("renders");
        jit_times.push(r.timings.dispatch);
        jit_image = r.image;
    }
    let jit_image = jit_image.unwrap();

    let mesh = dxr_driver::scene_mesh(&run).unwrap();
    let accel = dxr_runtime::AccelerationStructure::from_mesh(&mesh).unwrap();
    let cam = run
        .spec
        .camera
        .clone()
        .unwrap_or_else(dxr_driver::default_camera);
    let mut native_times = Vec::new();
    let mut native_image = Vec::new();
    for _ in 0..RUNS {
        let (img, t) = native(&accel, &cam, threads);
        native_times.push(t);
        native_image = img;
    }
    let mismatches = (0..SIZE * SIZE)
        .filter(|i| {
            let (x, y) = (i % SIZE, i / SIZE);
            jit_image.texel_f32(x, y) != native_image[*i as usize]
        })
        .count();

    let rays = (SIZE * SIZE) as f64;
    let jit = median(jit_times);
    let nat = median(native_times);
    let mr = |d: Duration| rays / d.as_secs_f64() / 1e6;
    println!("dxr-bench: pinhole sample, {SIZE}x{SIZE}, {} triangles, {threads} threads, median of {RUNS}", mesh.indices.len());
    println!(
        "  jit     : {:8.2} Mrays/s ({:.2} ms)",
        mr(jit),
        jit.as_secs_f64() * 1e3
    );
    println!(
        "  native  : {:8.2} Mrays/s ({:.2} ms)",
        mr(nat),
        nat.as_secs_f64() * 1e3
    );
    println!(
        "  ratio   : {:8.3} (jit / native throughput)",
        mr(jit) / mr(nat)
    );
    println!(
        "  compile : {:8.3} ms parse+check+jit, {:.3} ms in Cranelift",
        median(compile).as_secs_f64() * 1e3,
        median(jit_only).as_secs_f64() * 1e3
    );
    println!(
        "  images  : {} of {} pixels differ",
        mismatches,
        SIZE * SIZE
    );

    let (table, computed, same) = table_lookup(threads);
    println!("dxr-bench: 1024-entry static const table, 1024x1024 ray-generation threads, {threads} threads, median of {RUNS}");
    println!(
        "  table   : {:8.2} ms (lookup in the constant block; buffers {})",
        table.as_secs_f64() * 1e3,
        if same { "identical" } else { "DIFFER" }
    );
    println!(
        "  computed: {:8.2} ms (the same values computed; baseline)",
        computed.as_secs_f64() * 1e3
    );
    println!(
        "  ratio   : {:8.3} (table / computed time)",
        table.as_secs_f64() / computed.as_secs_f64()
    );

    let (synced, synced_right) = group_reduction("GroupMemoryBarrierWithGroupSync", threads);
    let (plain, _) = group_reduction("GroupMemoryBarrier", threads);
    let waits = GROUPS as f64 * 256.0 * 9.0;
    println!("dxr-bench: groupshared reduction, {GROUPS} groups of 256 threads, 9 barriers each, {threads} threads, median of {RUNS}");
    println!(
        "  sync    : {:8.2} ms (GroupMemoryBarrierWithGroupSync, coroutines; sums {})",
        synced.as_secs_f64() * 1e3,
        if synced_right { "right" } else { "WRONG" }
    );
    println!(
        "  no sync : {:8.2} ms (GroupMemoryBarrier, threads one after another; baseline)",
        plain.as_secs_f64() * 1e3
    );
    println!(
        "  ratio   : {:8.3} (sync / no sync time); {:.1} ns per thread and barrier",
        synced.as_secs_f64() / plain.as_secs_f64(),
        (synced.as_secs_f64() - plain.as_secs_f64()) / waits * 1e9 * threads as f64
    );
}
