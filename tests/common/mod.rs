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

/// Builds the registered plugin `name` of `kind` from the RON `config` for a control
/// period of `control_dt` (1 ms physics), as a scenario would.
pub fn build_plugin(
    kind: upright_core::PluginKind,
    name: &str,
    config: &str,
    control_dt: f64,
) -> upright_core::Built {
    let reg = upright::registry().expect("registry");
    let ctx = upright_core::BuildContext {
        seed: 0,
        control_dt,
        physics_dt: 0.001,
        base_dir: Path::new("."),
    };
    (reg.find(kind, name).expect("plugin").build)(
        &upright_core::config::ConfigSource::inline(config),
        &ctx,
    )
    .expect("build")
}
