//! Running the `upright` binary from an integration test of the root package.

use std::path::Path;
use std::process::Command;

/// Runs `bin` (the test's `env!("CARGO_BIN_EXE_upright")`) with `args` in the
/// repository `repo` and returns its standard output.
///
/// # Panics
/// If it cannot be started or exits unsuccessfully (its standard error is shown).
pub fn run_upright(bin: &str, repo: &Path, args: &[&str]) -> String {
    let out = Command::new(bin)
        .current_dir(repo)
        .args(args)
        .output()
        .expect("run upright");
    assert!(
        out.status.success(),
        "upright {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A path as `&str` for a command line.
///
/// # Panics
/// If it is not UTF-8.
pub fn arg(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}
