//! `dxr-bench hostcalls`: what one call into the runtime costs, per kind, measured as the
//! difference between two shaders that differ only in that call (both run in the same process,
//! interleaved, fastest of several runs). The scene is `samples/pinhole`'s octahedron; each
//! ray-generation thread loops `ITERATIONS` times.

use dxr_driver::{load, render, RenderOptions, Run};
use std::path::Path;
use std::time::Duration;

const SIZE: u32 = 256;
const ITERATIONS: u32 = 32;
/// Repetitions of a system value read inside one closest-hit invocation.
const READS: u32 = 16;
const RUNS: usize = 7;

/// The shader of one measurement: `work` runs in the ray-generation loop (with `i` the
/// iteration and `acc` a float accumulator), `hit` in the closest-hit shader (with `p.v` the
/// payload's float and `k` the loop index of a `READS`-long loop).
fn shader(work: &str, hit: &str) -> String {
    format!(
        r#"
RWTexture2D<float4> outTex;
cbuffer RayGenData {{ float3 wsCamPos; float3 wsCamU, wsCamV, wsCamW; }};
RaytracingAccelerationStructure sceneAccelStruct;
struct P {{ float v; }};
struct C {{ float v; }};

RayDesc toward(float3 d) {{
    RayDesc r;
    r.Origin = wsCamPos;
    r.Direction = d;
    r.TMin = 0;
    r.TMax = 1e30;
    return r;
}}

[shader("raygeneration")]
void PinholeCamera() {{
    uint2 px = DispatchRaysIndex().xy;
    float acc = 0;
    // Toward a face of the octahedron at the origin (not through an edge, where the watertight
    // test takes its exact fallback), and away from it.
    RayDesc hitRay = toward(normalize(float3(0.13, 0.07, 0) - wsCamPos));
    RayDesc missRay = toward(normalize(wsCamPos));
    for (uint i = 0; i < {ITERATIONS}; i++) {{
        {work}
    }}
    outTex[px] = float4(acc, 0, 0, 1);
}}

[shader("closesthit")]
void RayClosestHit(inout P p, BuiltInTriangleIntersectionAttributes a) {{
    for (uint k = 0; k < {READS}; k++) {{
        {hit}
    }}
}}

[shader("miss")]
void RayMiss(inout P p) {{ p.v += 1; }}

[shader("callable")]
void Call(inout C c) {{ c.v += 1; }}
"#
    )
}

const TRACE_HIT: &str =
    "P p = { 0 }; TraceRay(sceneAccelStruct, 0, 0xFF, 0, 1, 0, hitRay, p); acc += p.v;";

/// One row: the name, the measured shader and the baseline shader (work, hit), the calls the
/// measured shader makes beyond the baseline per loop iteration, and whether the measured run
/// takes the general traversal.
struct Row {
    name: &'static str,
    measured: (&'static str, &'static str),
    baseline: (&'static str, &'static str),
    calls_per_iteration: u32,
    visitor: bool,
}

fn rows() -> Vec<Row> {
    let loop_only = ("acc += i;", "p.v += k;");
    let hit_loop = (TRACE_HIT, "p.v += k;");
    let read = |name, expr: &'static str| Row {
        name,
        measured: (TRACE_HIT, expr),
        baseline: hit_loop,
        calls_per_iteration: READS,
        visitor: false,
    };
    vec![
        Row {
            name: "DispatchRaysIndex() in ray generation (context)",
            measured: ("acc += DispatchRaysIndex().x + i;", "p.v += k;"),
            baseline: loop_only,
            calls_per_iteration: 1,
            visitor: false,
        },
        Row {
            name: "TraceRay, a miss (miss shader runs)",
            measured: (
                "P p = { 0 }; TraceRay(sceneAccelStruct, 0, 0xFF, 0, 1, 0, missRay, p); acc += p.v;",
                "p.v += k;",
            ),
            baseline: loop_only,
            calls_per_iteration: 1,
            visitor: false,
        },
        Row {
            name: "TraceRay, an opaque hit (closest-hit runs), opaque path",
            measured: hit_loop,
            baseline: loop_only,
            calls_per_iteration: 1,
            visitor: false,
        },
        Row {
            name: "TraceRay, an opaque hit (closest-hit runs), visitor path",
            measured: hit_loop,
            baseline: loop_only,
            calls_per_iteration: 1,
            visitor: true,
        },
        Row {
            name: "CallShader (an empty callable)",
            measured: ("C c = { 0 }; CallShader(0, c); acc += c.v;", "p.v += k;"),
            baseline: loop_only,
            calls_per_iteration: 1,
            visitor: false,
        },
        read("PrimitiveIndex() in closest-hit (context)", "p.v += PrimitiveIndex() + k;"),
        read("InstanceID() in closest-hit (context)", "p.v += InstanceID() + k;"),
        read("WorldRayOrigin() in closest-hit (context)", "p.v += WorldRayOrigin().x + k;"),
        read("RayTCurrent() in closest-hit (context)", "p.v += RayTCurrent() + k;"),
        read(
            "ObjectRayOrigin() in closest-hit (host call)",
            "p.v += ObjectRayOrigin().x + k;",
        ),
        read(
            "ObjectToWorld3x4() in closest-hit (host call)",
            "p.v += ObjectToWorld3x4()[0][3] + k;",
        ),
    ]
}

fn prepare(base: &Run, (work, hit): (&str, &str)) -> Run {
    let mut r = base.clone();
    r.shader_text = shader(work, hit);
    r
}

fn time(run: &Run, visitor: bool) -> Duration {
    let opts = RenderOptions {
        width: Some(SIZE),
        height: Some(SIZE),
        threads: Some(1),
        visitor_traversal: visitor,
        ..Default::default()
    };
    render(run, &opts).expect("renders").timings.dispatch
}

pub fn run() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../samples/pinhole");
    let mut base = load(&root).expect("the sample loads");
    base.apply_sets(&["pipeline.callables=[\"Call\"]".into()])
        .expect("the callable table");
    let iterations = (SIZE * SIZE * ITERATIONS) as f64;
    println!(
        "dxr-bench hostcalls: {SIZE}x{SIZE} threads x {ITERATIONS} iterations, 1 thread, fastest of {RUNS} interleaved runs; ns per call beyond a baseline shader without it"
    );
    for row in rows() {
        let (m, b) = (prepare(&base, row.measured), prepare(&base, row.baseline));
        let (mut tm, mut tb) = (Vec::new(), Vec::new());
        for _ in 0..RUNS {
            tm.push(time(&m, row.visitor));
            tb.push(time(&b, false));
        }
        let (tm, tb) = (tm.into_iter().min().unwrap(), tb.into_iter().min().unwrap());
        let calls = iterations * row.calls_per_iteration as f64;
        println!(
            "  {:<58} {:7.1} ns/call  ({:.1} ms against {:.1} ms)",
            row.name,
            (tm.as_secs_f64() - tb.as_secs_f64()) * 1e9 / calls,
            tm.as_secs_f64() * 1e3,
            tb.as_secs_f64() * 1e3,
        );
    }
}
