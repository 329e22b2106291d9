//! The JIT against the IR interpreter: any text run as a run file's shader (an embedded
//! `/*@run … */` spec included; one thread, a one-element dispatch, a small loop budget) must
//! give the same buffers, image, printf lines and counters, or the same error, both ways. A
//! disagreement panics, so libFuzzer keeps the input.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let dir = std::env::temp_dir().join(format!("dxr-fuzz-diff-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let path = dir.join("input.hlsl");
    if std::fs::write(&path, text.as_bytes()).is_err() {
        return;
    }
    let Ok(run) = dxr_driver::load(&path) else { return };
    let opts = dxr_driver::RenderOptions {
        threads: Some(1),
        dispatch: Some([1, 1, 1]),
        loop_limit: Some(100_000),
        memory_limit: Some(256 << 20),
        print_limit: Some(64),
        ..Default::default()
    };
    let jit = dxr_driver::render(&run, &opts);
    if matches!(jit, Err(dxr_driver::RunError::Compile(_))) {
        return;
    }
    let interp = dxr_driver::render(
        &run,
        &dxr_driver::RenderOptions {
            backend: dxr_driver::Backend::Interpreter,
            ..opts
        },
    );
    let problems = hlsl_tests::compare_runs(&jit, &interp);
    assert!(problems.is_empty(), "JIT and interpreter disagree: {problems:?}");
});
