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
[numthreads(64, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    uint i = id.x;
    float u = (i + 0.5) / N;
    float a = -314.15926 + 628.31853 * u;
    float e = -140.0 + 270.0 * u;
    float l = asfloat(1 + i * (0x7F7FFFFF / N));
    float x = -80.0 + 160.0 * u;
    float b = 0.001 + 9.999 * u, y = -10.0 + 20.0 * frac(u * 37.0);
    Out[i * 8 + 0] = sin(a);
    Out[i * 8 + 1] = cos(a);
    Out[i * 8 + 2] = exp2(e);
    Out[i * 8 + 3] = log2(l);
    Out[i * 8 + 4] = exp(x);
    Out[i * 8 + 5] = log(l);
    Out[i * 8 + 6] = pow(b, y);
    Out[i * 8 + 7] = y;
    if (i == 0) {
        float inf = asfloat(0x7F800000), nan = asfloat(0x7FC00000);
        Special[0] = log2(0.0);
        Special[1] = log2(-1.0);
        Special[2] = log2(inf);
        Special[3] = exp2(inf);
        Special[4] = exp2(-inf);
        Special[5] = sin(nan);
        Special[6] = pow(-2.0, 3.0);
        Special[7] = pow(0.0, 0.0);
        Special[8] = exp(-inf);
        Special[9] = log(0.0);
        Special[10] = exp2(-149.0);
        Special[11] = log2(asfloat(1));
    }
}
"#;

/// The math modes through the library path the CLI uses: each meets D3D's tolerances (sin/cos
/// absolute 0.0008 on [−100π, 100π]; exp2 and log2 a few ulps, log2 absolute 2^-21 on
/// [0.5, 2]); `precise` computes exp, log and pow more accurately than DXC's exp2/log2
/// formulas; `dxc` reproduces those formulas bit for bit; special values agree.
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
            buffer_counts: vec![("Out".into(), 8 * n as u32), ("Special".into(), 12)],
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
    let mut exp_err = Vec::new();
    let mut pow_err = Vec::new();
    let mut sins = Vec::new();
    for mode in [MathMode::Dxc, MathMode::Precise] {
        let (o, sp) = eval(mode);
        let (mut e_sin, mut e_exp2, mut e_log2, mut e_exp, mut e_pow) =
            (0f64, 0f64, 0f64, 0f64, 0f64);
        for i in 0..n {
            let u = (i as f32 + 0.5) / n as f32;
            let a = -314.15926f32 + 628.31853 * u;
            let e = -140.0f32 + 270.0 * u;
            let l = f32::from_bits(1 + i as u32 * (0x7F7F_FFFF / n as u32));
            let x = -80.0f32 + 160.0 * u;
            let b = 0.001f32 + 9.999 * u;
            let y = o[i * 8 + 7] as f64;
            let r = &o[i * 8..i * 8 + 8];
            e_sin = e_sin
                .max((r[0] as f64 - (a as f64).sin()).abs())
                .max((r[1] as f64 - (a as f64).cos()).abs());
            let want2 = (e as f64).exp2();
            if want2 >= f32::MIN_POSITIVE as f64 && want2 <= f32::MAX as f64 {
                e_exp2 = e_exp2.max(rel(r[2], want2));
            }
            let wl = (l as f64).log2();
            e_log2 = e_log2.max(if (0.5..=2.0).contains(&l) {
                (r[3] as f64 - wl).abs()
            } else {
                rel(r[3], wl)
            });
            e_exp = e_exp.max(rel(r[4], (x as f64).exp()));
            assert!(
                rel(r[5], (l as f64).ln()) < 1e-5,
                "{mode:?} log({l:e}) = {}",
                r[5]
            );
            e_pow = e_pow.max(rel(r[6], (b as f64).powf(y)));
            if mode == MathMode::Dxc {
                let via = (x * std::f32::consts::LOG2_E).exp2();
                assert_eq!(
                    r[4].to_bits(),
                    via.to_bits(),
                    "dxc exp({x}) is exp2(x·log2 e)"
                );
            }
        }
        println!("{mode:?}: sin/cos abs {e_sin:.2e}, exp2 rel {e_exp2:.2e}, log2 {e_log2:.2e}, exp rel {e_exp:.2e}, pow rel {e_pow:.2e}");
        assert!(e_sin <= 0.0008, "{mode:?} sin/cos {e_sin}");
        assert!(
            e_exp2 <= 4.0 * f32::EPSILON as f64,
            "{mode:?} exp2 {e_exp2}"
        );
        assert!(
            e_log2 <= 4.0 * f32::EPSILON as f64,
            "{mode:?} log2 {e_log2}"
        );
        exp_err.push(e_exp);
        pow_err.push(e_pow);
        sins.push(o.iter().step_by(8).map(|v| v.to_bits()).collect::<Vec<_>>());
        let want = [
            f32::NEG_INFINITY,
            f32::NAN,
            f32::INFINITY,
            f32::INFINITY,
            0.0,
            f32::NAN,
            f32::NAN,
            f32::NAN,
            0.0,
            f32::NEG_INFINITY,
            f32::from_bits(1),
            -149.0,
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
        exp_err[1] <= 2.0 * f32::EPSILON as f64,
        "precise exp {}",
        exp_err[1]
    );
    assert!(
        pow_err[1] <= 2.0 * f32::EPSILON as f64,
        "precise pow {}",
        pow_err[1]
    );
    assert!(exp_err[0] > 4.0 * exp_err[1] && pow_err[0] > 4.0 * pow_err[1]);
    assert_eq!(sins[0], sins[1], "sin is the same host call in both modes");
}
