//! What the command-line test binaries share: the workspace, running `dxr-run` in it, and a
//! scratch folder per test binary.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The repository root, where `dxr-run` runs.
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs `dxr-run` in the workspace: (exit code, stdout, stderr).
pub fn dxr_run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_dxr-run"))
        .args(args)
        .current_dir(workspace())
        .output()
        .expect("dxr-run runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A path in this test process's scratch folder (`prefix` names the test binary).
pub fn scratch(prefix: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("{prefix}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}
