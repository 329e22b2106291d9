//! The preprocessor alone, with headers `a.h` and `b.h` that include each other: macros,
//! conditionals and includes of any shape end with diagnostics.
#![no_main]
use libfuzzer_sys::fuzz_target;

struct Headers;
impl dxr_syntax::IncludeHandler for Headers {
    fn include(&mut self, path: &str, _: bool, _: &str) -> Result<(String, String), String> {
        match path {
            "a.h" => Ok(("a.h".into(), "#include \"b.h\"\n#define A(x) B(x) + B(x)\n".into())),
            "b.h" => Ok(("b.h".into(), "#include \"a.h\"\n#define B(x) (x)\n".into())),
            _ => Err("not found".into()),
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data).into_owned();
    let mut sources = dxr_diag::SourceMap::new();
    let file = sources.add("fuzz.hlsl", text);
    let _ = dxr_syntax::preprocess(
        &mut sources,
        file,
        &dxr_syntax::PreprocessOptions::default(),
        &mut Headers,
    );
});
