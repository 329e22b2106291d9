//! Any text through the whole compiler (preprocessor, parser, sema, stage checks, Cranelift):
//! diagnostics or a library, never a panic, a hang or a stack overflow.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data).into_owned();
    let mut sources = dxr_diag::SourceMap::new();
    let file = sources.add("fuzz.hlsl", text);
    let _ = dxr_compiler::compile(&mut sources, file, &dxr_compiler::Options::default());
});
