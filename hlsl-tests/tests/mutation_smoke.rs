//! A short, deterministic mutation smoke test: every `.hlsl` case, cut, spliced and corrupted
//! in fixed ways, goes through `check` (preprocess, parse, sema, stage checks) and, for those
//! that still compile, through code generation. Whatever the input, the compiler returns
//! diagnostics or a library; a panic fails the test with the mutated source's recipe.
//! (Fuzzing proper runs for hours with `cargo fuzz`; this keeps a floor in every `cargo test`.)

use std::path::Path;

const FRAGMENTS: &[&str] = &[
    "(",
    ")",
    "{",
    "}",
    "[",
    "]",
    ";",
    ",",
    "<",
    ">",
    "#define X X X\n",
    "#if 1\n",
    "#endif\n",
    "\"",
    "'",
    "/*",
    "*/",
    "\\\n",
    "0x",
    "1e40",
    "-2147483648",
    "4294967296",
    "float4x4",
    "RWTexture2D<float4>",
    "TraceRay(",
    "[shader(\"miss\")]",
    "struct S { S s; };",
    "::",
    ".x",
    "uint3(",
    "?",
    ":",
    "= =",
    "return",
    "static",
    "groupshared",
    "\u{feff}",
    "\0",
    "é",
];

fn mutate(src: &str, rng: &mut hlsl_tests::Rng) -> (String, String) {
    let chars: Vec<char> = src.chars().collect();
    let n = chars.len();
    let a = rng.below(n);
    let b = (a + 1 + rng.below(64)).min(n);
    let s: String;
    let what;
    match rng.below(5) {
        0 => {
            s = chars[..a].iter().chain(&chars[b..]).collect();
            what = format!("delete chars {a}..{b}");
        }
        1 => {
            let frag = FRAGMENTS[rng.below(FRAGMENTS.len())];
            s = chars[..a].iter().collect::<String>()
                + frag
                + &chars[a..].iter().collect::<String>();
            what = format!("insert {frag:?} at {a}");
        }
        2 => {
            let piece: String = chars[a..b].iter().collect();
            let at = rng.below(n);
            s = chars[..at].iter().collect::<String>()
                + &piece
                + &chars[at..].iter().collect::<String>();
            what = format!("copy chars {a}..{b} to {at}");
        }
        3 => {
            s = chars[..a].iter().collect();
            what = format!("truncate at {a}");
        }
        _ => {
            let mut c = chars.clone();
            let k = rng.below(n);
            c.swap(a, k.min(n.saturating_sub(1)));
            s = c.into_iter().collect();
            what = format!("swap chars {a} and {k}");
        }
    }
    (s, what)
}

#[test]
fn mutated_cases_never_panic() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["syntax", "sema", "stage", "run", "ir"] {
        files.extend(hlsl_tests::collect(&root.join(dir)));
    }
    files.sort();
    // `DXR_MUTATIONS=N` (default 4 per case) and `DXR_MUTATION_SEED` for longer local runs.
    let per: usize = hlsl_tests::env_number("DXR_MUTATIONS", 4);
    let seed: u64 = hlsl_tests::env_number("DXR_MUTATION_SEED", 0x0005_EED0_FD15_EA5E);
    let mut rng = hlsl_tests::Rng(seed | 1);
    let (mut checked, mut compiled) = (0, 0);
    let mut failures = Vec::new();
    for f in &files {
        let Ok(text) = std::fs::read_to_string(f) else {
            continue;
        };
        if text.is_empty() {
            continue;
        }
        for _ in 0..per {
            let (src, what) = mutate(&text, &mut rng);
            let outcome = std::panic::catch_unwind(|| {
                let mut sources = dxr_diag::SourceMap::new();
                let file = sources.add("mutated.hlsl", src.clone());
                let opts = dxr_compiler::Options::default();
                dxr_compiler::compile(&mut sources, file, &opts).is_ok()
            });
            checked += 1;
            match outcome {
                Ok(true) => compiled += 1,
                Ok(false) => {}
                Err(_) => failures.push(format!("{}: {what}", f.display())),
            }
        }
    }
    println!(
        "mutation smoke: {checked} mutated inputs, {compiled} still compiled, {} panics",
        failures.len()
    );
    assert!(
        failures.is_empty(),
        "the compiler panicked on:\n{}",
        failures.join("\n")
    );
}

/// The run cases, mutated the same way: every mutant that still compiles runs through the JIT
/// and through the IR interpreter (one thread, a small loop budget), and the two must agree
/// bit for bit — buffers, image, printf lines, counters, or the same error.
#[test]
fn mutated_run_cases_agree_with_the_interpreter() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let files = hlsl_tests::collect(&root.join("run"));
    let per: usize = hlsl_tests::env_number("DXR_MUTATIONS", 4);
    let seed: u64 = hlsl_tests::env_number("DXR_MUTATION_SEED", 0x0D1F_F0D1_FF0D_1FF5);
    let mut rng = hlsl_tests::Rng(seed | 1);
    let (mut tried, mut ran) = (0, 0);
    let mut failures = Vec::new();
    for f in &files {
        let Ok(text) = std::fs::read_to_string(f) else {
            continue;
        };
        let Ok(t) = hlsl_tests::parse_test(f, &text) else {
            continue;
        };
        if t.render.is_some() {
            continue; // the case renders another file
        }
        let Ok(run) = dxr_driver::load(f) else {
            continue;
        };
        let opts = dxr_driver::RenderOptions {
            threads: Some(1),
            loop_limit: Some(100_000),
            ..hlsl_tests::render_options(&hlsl_tests::TestFile {
                path: f.clone(),
                ..t
            })
        };
        for _ in 0..per {
            let (src, what) = mutate(&text, &mut rng);
            let mut mutant = run.clone();
            mutant.shader_text = src;
            tried += 1;
            let jit = dxr_driver::render(&mutant, &opts);
            if matches!(jit, Err(dxr_driver::RunError::Compile(_))) {
                continue;
            }
            ran += 1;
            let interp = dxr_driver::render(
                &mutant,
                &dxr_driver::RenderOptions {
                    backend: dxr_driver::Backend::Interpreter,
                    ..opts.clone()
                },
            );
            let problems = hlsl_tests::compare_runs(&jit, &interp);
            if !problems.is_empty() {
                failures.push(format!("{}: {what}: {}", f.display(), problems.join("; ")));
            }
        }
    }
    println!(
        "differential smoke: {tried} mutated run cases, {ran} compiled and ran both ways, {} disagreed",
        failures.len()
    );
    assert!(
        failures.is_empty(),
        "the JIT and the interpreter disagree on:\n{}",
        failures.join("\n")
    );
}
