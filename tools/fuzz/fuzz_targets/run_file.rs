//! Run files: any text parsed as a run file (TOML, then the run-file schema); errors are values.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = dxr_driver::runfile::parse(&text);
});
