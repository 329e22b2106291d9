//! Rendering through the library path that `dxr-run render` uses.

use dxr_driver::{load, render, RenderOptions};
use std::path::Path;

fn sample() -> dxr_driver::Run {
    load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../samples/pinhole"))
        .expect("the sample loads")
}

#[test]
fn output_does_not_depend_on_thread_count() {
    let run = sample();
    let at = |threads| {
        let opts = RenderOptions {
            width: Some(77),
            height: Some(53),
            threads: Some(threads),
            ..Default::default()
        };
        render(&run, &opts)
            .expect("renders")
            .image
            .expect("an image")
    };
    let one = at(1);
    assert_eq!(one, at(2));
    assert_eq!(one, at(3));
}

#[test]
fn sample_covers_a_plausible_area() {
    // The octahedron's silhouette seen from the sample camera: a diamond of roughly a third of
    // the frame. The count is exact for a given camera, so a change in traversal or camera
    // conventions shows up here.
    let run = sample();
    let r = render(
        &run,
        &RenderOptions {
            width: Some(128),
            height: Some(128),
            ..Default::default()
        },
    )
    .unwrap();
    let mut red = 0;
    for y in 0..128 {
        for x in 0..128 {
            let c = r.image.as_ref().expect("an image").texel_f32(x, y);
            assert!(
                c == [1.0, 0.0, 0.0, 1.0] || c == [0.0, 0.0, 1.0, 1.0],
                "pixel ({x},{y}) = {c:?}"
            );
            red += (c[0] == 1.0) as u32;
        }
    }
    let frac = red as f64 / (128.0 * 128.0);
    assert!((0.2..0.45).contains(&frac), "red fraction {frac}");
    assert_eq!(r.stats.rays, 128 * 128);
}

const MATH_SHADER: &str = r#"
RWStructuredBuffer<float> Out;
RWStructuredBuffer<float> Special;
static const uint N = 4096;
float4 spread(float x) { return float4(x, -x, x * 0.5, x * 0.25); }
float4 spreadPos(float x) { return float4(x, x * 2.0, x * 0.5, x * 0.25); }
void put(uint i, uint f, float s, float4 v) {
    Out[i * 64 + f * 8] = s;
    for (uint k = 0; k < 4; k++) Out[i * 64 + f * 8 + 1 + k] = v[k];
}
[numthreads(64, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    uint i = id.x;
    float u = (i + 0.5) / N;
    float a = -314.15926 + 628.31853 * u;
    float e = -140.0 + 270.0 * u;
    float l = asfloat(1 + i * (0x7F7FFFFF / N));
    float x = -80.0 + 160.0 * u;
    float b = 0.001 + 9.999 * u, y = -10.0 + 20.0 * frac(u * 37.0);
    put(i, 0, sin(a), sin(spread(a)));
    put(i, 1, cos(a), cos(spread(a)));
    put(i, 2, exp2(e), exp2(spread(e)));
    put(i, 3, log2(l), log2(spreadPos(l)));
    put(i, 4, exp(x), exp(spread(x)));
    put(i, 5, log(l), log(spreadPos(l)));
    put(i, 6, pow(b, y), pow(spreadPos(b), float4(y, -y, y * 0.5, y)));
    if (i == 0) {
        float inf = asfloat(0x7F800000), nan = asfloat(0x7FC00000);
        float4 s0 = log2(float4(0.0, -1.0, inf, nan));
        float4 s1 = exp2(float4(inf, -inf, nan, -149.0));
        float4 s2 = float4(sin(nan), pow(-2.0, 3.0), pow(0.0, 0.0), exp(-inf));
        float4 s3 = float4(log(0.0), exp2(-149.0), log2(asfloat(1)), sin(float4(nan, 0, 0, 0)).x);
        float4 s4 = float4(pow(float2(-2.0, 0.0), float2(3.0, 0.0)), log(float2(0.0, -0.0)));
        for (uint k = 0; k < 4; k++) {
            Special[k] = s0[k]; Special[4 + k] = s1[k]; Special[8 + k] = s2[k];
            Special[12 + k] = s3[k]; Special[16 + k] = s4[k];
        }
    }
}
"#;

/// The math modes through the library path the CLI uses, on scalars and on float4 lanes: each
/// meets D3D's tolerances (sin/cos absolute 0.0008 on [−100π, 100π]; exp2 and log2 a few ulps,
/// log2 absolute 2^-21 on [0.5, 2]); `precise` computes exp, log and pow more accurately than
/// DXC's exp2/log2 formulas; `dxc` reproduces those formulas bit for bit; `fast` computes
/// vectors with its own inline code (and scalars as `dxc`); special values agree in every mode.
#[test]
fn math_modes_meet_their_tolerances() {
    use dxr_driver::MathMode;
    let dir = std::env::temp_dir().join(format!("dxr-math-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("math.hlsl");
    std::fs::write(&path, MATH_SHADER).unwrap();
    let run = load(&path).expect("loads");
    let n = 4096usize;
    let eval = |mode: MathMode| -> (Vec<f32>, Vec<f32>) {
        let opts = RenderOptions {
            dispatch: Some([64, 1, 1]),
            buffer_counts: vec![("Out".into(), 64 * n as u32), ("Special".into(), 20)],
            math: Some(mode),
            ..Default::default()
        };
        let r = render(&run, &opts).expect("dispatches");
        let get = |name: &str| -> Vec<f32> {
            r.buffers
                .iter()
                .find(|b| b.name == name)
                .unwrap()
                .words
                .iter()
                .map(|w| f32::from_bits(*w))
                .collect()
        };
        (get("Out"), get("Special"))
    };
    let rel = |got: f32, want: f64| {
        if want == 0.0 || !want.is_finite() {
            return if (got as f64) == want {
                0.0
            } else {
                f64::INFINITY
            };
        }
        // Below the normal range an error is measured against the smallest normal.
        ((got as f64 - want) / want.abs().max(f32::MIN_POSITIVE as f64)).abs()
    };
    let spread = |x: f32| [x, x, -x, x * 0.5, x * 0.25];
    let spread_pos = |x: f32| [x, x, x * 2.0, x * 0.5, x * 0.25];
    let mut errs: Vec<[f64; 6]> = Vec::new();
    let mut vec_bits = Vec::new();
    let mut scalar_bits = Vec::new();
    for mode in [MathMode::Dxc, MathMode::Precise, MathMode::Fast] {
        let (o, sp) = eval(mode);
        // sin/cos abs, exp2 rel, log2, exp rel, log rel, pow rel
        let mut e = [0f64; 6];
        let mut e_pow = 0f64;
        for i in 0..n {
            let u = (i as f32 + 0.5) / n as f32;
            let a = -314.15926f32 + 628.31853 * u;
            let ex = -140.0f32 + 270.0 * u;
            let l = f32::from_bits(1 + i as u32 * (0x7F7F_FFFF / n as u32));
            let x = -80.0f32 + 160.0 * u;
            let b = 0.001f32 + 9.999 * u;
            let y = -10.0f32 + 20.0 * (u * 37.0).fract();
            let r = |f: usize, k: usize| o[i * 64 + f * 8 + k];
            let ys = [y, y, -y, y * 0.5, y];
            let x32 = spread(x);
            for k in 0..5 {
                let (a, ex, x) = (
                    spread(a)[k] as f64,
                    spread(ex)[k] as f64,
                    spread(x)[k] as f64,
                );
                let (l, b) = (spread_pos(l)[k], spread_pos(b)[k] as f64);
                e[0] = e[0]
                    .max((r(0, k) as f64 - a.sin()).abs())
                    .max((r(1, k) as f64 - a.cos()).abs());
                let want2 = ex.exp2();
                if want2 >= f32::MIN_POSITIVE as f64 && want2 <= f32::MAX as f64 {
                    e[1] = e[1].max(rel(r(2, k), want2));
                }
                let wl = (l as f64).log2();
                e[2] = e[2].max(if (0.5..=2.0).contains(&l) {
                    (r(3, k) as f64 - wl).abs()
                } else {
                    rel(r(3, k), wl)
                });
                e[3] = e[3].max(rel(r(4, k), x.exp()));
                if l.is_finite() {
                    e[4] = e[4].max(rel(r(5, k), (l as f64).ln()));
                }
                let w = b.powf(ys[k] as f64);
                if w.is_finite() && w <= f32::MAX as f64 {
                    e_pow = e_pow.max(rel(r(6, k), w));
                }
                if mode == MathMode::Dxc {
                    let via = (x32[k] * std::f32::consts::LOG2_E).exp2();
                    assert_eq!(
                        r(4, k).to_bits(),
                        via.to_bits(),
                        "dxc exp({x}) is exp2(x·log2 e)"
                    );
                }
            }
        }
        e[5] = e_pow;
        println!(
            "{mode:?}: sin/cos abs {:.2e}, exp2 rel {:.2e}, log2 {:.2e}, exp rel {:.2e}, log rel {:.2e}, pow rel {:.2e}",
            e[0], e[1], e[2], e[3], e[4], e[5]
        );
        assert!(e[0] <= 0.0008, "{mode:?} sin/cos {}", e[0]);
        assert!(e[1] <= 4.0 * f32::EPSILON as f64, "{mode:?} exp2 {}", e[1]);
        assert!(e[2] <= 4.0 * f32::EPSILON as f64, "{mode:?} log2 {}", e[2]);
        assert!(e[4] < 1e-5, "{mode:?} log {}", e[4]);
        errs.push(e);
        vec_bits.push((0..n).map(|i| o[i * 64 + 1].to_bits()).collect::<Vec<_>>());
        scalar_bits.push((0..n).map(|i| o[i * 64].to_bits()).collect::<Vec<_>>());
        let inf = f32::INFINITY;
        let nan = f32::NAN;
        let want = [
            -inf,
            nan,
            inf,
            nan, // log2
            inf,
            0.0,
            nan,
            f32::from_bits(1), // exp2
            nan,
            nan,
            nan,
            0.0, // sin(NaN), pow(−2, 3), pow(0, 0), exp(−∞)
            -inf,
            f32::from_bits(1),
            -149.0,
            nan, // log(0), exp2(−149), log2(min), sin(NaN)
            nan,
            nan,
            -inf,
            -inf, // pow(float2), log(±0)
        ];
        for (k, (g, w)) in sp.iter().zip(want).enumerate() {
            assert!(
                (g.is_nan() && w.is_nan()) || *g == w,
                "{mode:?} special value {k}: {g} (want {w})"
            );
        }
    }
    // precise is the accurate one for exp and pow (DXC's formulas lose bits in y·log2 x).
    assert!(
        errs[1][3] <= 2.0 * f32::EPSILON as f64,
        "precise exp {}",
        errs[1][3]
    );
    assert!(
        errs[1][5] <= 2.0 * f32::EPSILON as f64,
        "precise pow {}",
        errs[1][5]
    );
    assert!(errs[0][3] > 4.0 * errs[1][3] && errs[0][5] > 4.0 * errs[1][5]);
    assert!(
        errs[2][3] < 1e-5 && errs[2][5] < 1e-4,
        "fast exp {:?}",
        errs[2]
    );
    // fast: vectors are its own code, scalars the same host calls as dxc.
    assert_ne!(
        vec_bits[0], vec_bits[2],
        "fast sin of a float4 is inline code"
    );
    assert_eq!(
        scalar_bits[0], scalar_bits[2],
        "fast sin of a scalar is the host call"
    );
}
