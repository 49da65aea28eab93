//! Helpers shared by the command-line tests (`mod common;` in each).

#![allow(dead_code)] // each test file uses some of them

use std::path::Path;
use std::process::{Command, Output};

/// Runs the `upright` binary with `args` in `dir`.
pub fn upright(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_upright"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run upright")
}

/// Writes `text` to `s.ron` in a fresh directory and runs `upright check s.ron`:
/// (exit status, stderr).
pub fn check_text(text: &str) -> (i32, String) {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("s.ron"), text).expect("write");
    let out = upright(&["check", "s.ron"], dir.path());
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}
