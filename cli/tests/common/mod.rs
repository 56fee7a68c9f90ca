//! What the binary's tests share: running it, and files for its input.

use std::io::Write;
use std::process::{Command, Output};

/// Runs the `gyroarray` binary with `args`.
pub(crate) fn gyroarray(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gyroarray"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Writes `contents` to `name` in this test binary's own temporary folder.
pub(crate) fn temp(name: &str, contents: &str) -> std::path::PathBuf {
    let exe = std::env::current_exe().expect("a test binary has a path");
    let stem = exe.file_stem().and_then(|s| s.to_str()).unwrap_or("test");
    let dir = std::env::temp_dir().join(format!("gyroarray-{stem}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::File::create(&path)
        .unwrap()
        .write_all(contents.as_bytes())
        .unwrap();
    path
}

/// The JSON `out` printed on stdout, after checking the command succeeded (its stderr in the
/// failure message).
#[allow(dead_code)] // not every test binary reads JSON
pub(crate) fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}
