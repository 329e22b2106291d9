//! `dxr-bench reorder`: what `dx::MaybeReorderThread` gains or costs, the same shader with
//! reordering on and off (`--no-reorder`), interleaved in one run, fastest of several.
//!
//! - "alternating materials": one quad seen head-on by an orthographic camera; every pixel's
//!   hit is sent by `SetShaderTableIndex` to one of 8 closest-hit shaders by a hash of the pixel
//!   (the materials alternate pixel by pixel), and each reads 64 random `float4`s of its own
//!   256 KiB table (the 8 tables together are 2 MiB, twice one core's L2).
//! - "path tracer": `samples/pathtracer/ser.toml` (reordering by material at every bounce).
//! - Baselines in the same run: the same pictures traced without hit objects (TraceRay, with
//!   the material chosen by the same hash), for what the hit object itself costs.

use dxr_driver::{load, render, RenderOptions, Run};
use std::path::Path;
use std::time::Duration;

const RUNS: usize = 7;
const MATERIALS: u32 = 8;
/// `float4`s per material table (256 KiB).
const TABLE: u32 = 16384;
const READS: u32 = 64;

fn shader(ser: bool) -> String {
    let mut s = format!(
        r#"
RWTexture2D<float4> outTex;
RaytracingAccelerationStructure sceneAccelStruct;
struct P {{ float4 c; uint seed; uint material; }};

uint pcg(uint v) {{
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}}

[shader("raygeneration")]
void PinholeCamera() {{
    uint2 px = DispatchRaysIndex().xy;
    float2 uv = (px + 0.5) / (float2)DispatchRaysDimensions().xy;
    RayDesc r = {{ float3(uv * 1.6 - 0.8, -2), 0, float3(0, 0, 1), 100 }};
    uint material = pcg(px.x * 7919u + px.y) % {MATERIALS};
    P p = {{ float4(0, 0, 0, 0), pcg(px.x + 65536u * px.y), material }};
"#
    );
    if ser {
        s.push_str(
            "    dx::HitObject h = dx::HitObject::TraceRay(sceneAccelStruct, RAY_FLAG_FORCE_OPAQUE, 0xFF, 0, 1, 0, r, p);\n    h.SetShaderTableIndex(material);\n    dx::MaybeReorderThread(h);\n    dx::HitObject::Invoke(h, p);\n",
        );
    } else {
        s.push_str(
            "    TraceRay(sceneAccelStruct, RAY_FLAG_FORCE_OPAQUE, 0xFF, material, 0, 0, r, p);\n",
        );
    }
    s.push_str(
        "    outTex[px] = p.c;\n}\n\n[shader(\"miss\")]\nvoid RayMiss(inout P p) { p.c = 0; }\n",
    );
    for k in 0..MATERIALS {
        // Each material's own table and its own arithmetic, so each is its own code and data.
        s.push_str(&format!(
            r#"
StructuredBuffer<float4> Table{k};
[shader("closesthit")]
void Material{k}(inout P p, BuiltInTriangleIntersectionAttributes a) {{
    float4 acc = float4(a.barycentrics, {k}, 1);
    uint seed = p.seed;
    for (uint i = 0; i < {READS}; i++) {{
        seed = pcg(seed);
        acc = acc * {scale} + Table{k}[seed % {TABLE}] + sin(acc.yzwx * {freq});
    }}
    p.c = acc;
}}
"#,
            scale = 0.5 + k as f32 * 0.03125,
            freq = 1.0 + k as f32,
        ));
    }
    s
}

/// The run: a run file and its shader written to a scratch folder, then loaded.
fn scene(ser: bool) -> Run {
    let dir = std::env::temp_dir().join(format!("dxr-bench-reorder-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    let name = if ser { "ser" } else { "plain" };
    std::fs::write(dir.join(format!("{name}.hlsl")), shader(ser)).expect("writes");
    let groups: Vec<String> = (0..MATERIALS)
        .map(|k| format!("{{ closest_hit = \"Material{k}\" }}"))
        .collect();
    let mut toml = format!(
        "shader = \"{name}.hlsl\"\n[pipeline]\nraygen = \"PinholeCamera\"\nmiss = [\"RayMiss\"]\nhit_groups = [{}]\n[scene]\npositions = [[-1.0, -1.0, 0.0], [-1.0, 1.0, 0.0], [1.0, 1.0, 0.0], [1.0, -1.0, 0.0]]\nindices = [[0, 1, 2], [0, 2, 3]]\n",
        groups.join(", ")
    );
    for k in 0..MATERIALS {
        toml.push_str(&format!("[buffers.Table{k}]\ncount = {TABLE}\n"));
    }
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, toml).expect("writes");
    load(&file).expect("the benchmark's run file loads")
}

fn time(run: &Run, size: Option<u32>, threads: usize, reorder: bool) -> Duration {
    let opts = RenderOptions {
        width: size,
        height: size,
        threads: Some(threads),
        no_reorder: !reorder,
        ..Default::default()
    };
    render(run, &opts).expect("renders").timings.dispatch
}

pub fn run(thread_counts: &[usize]) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let (ser, plain) = (scene(true), scene(false));
    let mut pt = load(&root.join("samples/pathtracer/ser.toml")).expect("ser.toml loads");
    pt.apply_sets(&["cbuffer.spp=4".to_string()]).expect("spp");
    let pt_plain = load(&root.join("samples/pathtracer")).expect("the path tracer loads");
    let mut pt_plain = pt_plain;
    pt_plain
        .apply_sets(&["cbuffer.spp=4".to_string()])
        .expect("spp");
    println!(
        "dxr-bench reorder: MaybeReorderThread on and off (--no-reorder), and TraceRay without hit objects, fastest of {RUNS} interleaved runs; gain = time off / time on (> 1: reordering pays)"
    );
    println!(
        "  {:<40} {:>7} {:>10} {:>10} {:>10} {:>7} {:>9}",
        "scene", "threads", "on (ms)", "off (ms)", "TraceRay", "gain", "SER cost"
    );
    let cases: [(&str, &Run, &Run, Option<u32>); 2] = [
        ("alternating materials 512x512", &ser, &plain, Some(512)),
        ("path tracer 256x256, 4 spp", &pt, &pt_plain, Some(256)),
    ];
    for (name, ser, plain, size) in cases {
        for &threads in thread_counts {
            let (mut on, mut off, mut base) = (Vec::new(), Vec::new(), Vec::new());
            for _ in 0..RUNS {
                on.push(time(ser, size, threads, true));
                off.push(time(ser, size, threads, false));
                base.push(time(plain, size, threads, true));
            }
            let best = |v: Vec<Duration>| v.into_iter().min().unwrap().as_secs_f64() * 1e3;
            let (on, off, base) = (best(on), best(off), best(base));
            println!(
                "  {name:<40} {threads:>7} {on:>10.1} {off:>10.1} {base:>10.1} {:>7.2} {:>9.2}",
                off / on,
                off / base
            );
        }
    }
}
