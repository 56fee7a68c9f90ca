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

/// Writes `contents` to `name` in this test binary's own temporary folder. Written under a
/// name of its own, then renamed: tests run in parallel, and one writing a file another is
/// reading would truncate it under the reader (it happened: "the file has no data rows").
#[allow(dead_code)] // not every test binary writes files
pub(crate) fn temp(name: &str, contents: &str) -> std::path::PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static WRITES: AtomicUsize = AtomicUsize::new(0);
    let exe = std::env::current_exe().expect("a test binary has a path");
    let stem = exe.file_stem().and_then(|s| s.to_str()).unwrap_or("test");
    let dir = std::env::temp_dir().join(format!("gyroarray-{stem}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let part = dir.join(format!(
        "{name}.part{}",
        WRITES.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::File::create(&part)
        .unwrap()
        .write_all(contents.as_bytes())
        .unwrap();
    std::fs::rename(&part, &path).unwrap();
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

/// The validator of the schema `gyroarray schema command` prints.
#[allow(dead_code)] // not every test binary checks a schema
pub(crate) fn schema_validator(command: &str) -> jsonschema::Validator {
    let schema = json(&gyroarray(&["schema", command]));
    jsonschema::validator_for(&schema).expect("a valid JSON Schema")
}

/// Asserts that `doc` is valid against `schema`, listing every violation where it is not.
#[allow(dead_code)]
pub(crate) fn assert_valid(schema: &jsonschema::Validator, doc: &serde_json::Value, what: &str) {
    let errors: Vec<String> = schema
        .iter_errors(doc)
        .map(|e| format!("{}: {e}", e.instance_path))
        .collect();
    assert!(errors.is_empty(), "{what}: {errors:#?}");
}
