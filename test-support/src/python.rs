//! The Python interpreter of the tests that check upright against independent
//! readers and writers (the `mcap`, `mcap-ros2-support` and `jsonschema` packages
//! from PyPI; `.ci/run` installs them into a virtual environment).
//!
//! The interpreter is `$UPRIGHT_PYTHON`, else `python3`, if it can import the
//! modules the test needs. Without one, [`independent_python`] returns `None` after
//! saying so on stderr, and the test passes without checking, unless
//! `UPRIGHT_REQUIRE_PYTHON=1` (set by `.ci/run`): then it panics.

use std::path::PathBuf;
use std::process::Command;

/// A Python interpreter that imports every module of `modules` (e.g.
/// `["mcap", "jsonschema"]`), or `None` (module doc).
///
/// # Panics
/// If there is none and `UPRIGHT_REQUIRE_PYTHON=1`.
pub fn independent_python(modules: &[&str]) -> Option<PathBuf> {
    let candidate =
        std::env::var_os("UPRIGHT_PYTHON").map_or_else(|| PathBuf::from("python3"), PathBuf::from);
    let import = format!("import {}", modules.join(", "));
    let why = match Command::new(&candidate).args(["-c", &import]).output() {
        Ok(o) if o.status.success() => return Some(candidate),
        Ok(o) => format!(
            "{} cannot `{import}`: {}",
            candidate.display(),
            String::from_utf8_lossy(&o.stderr).trim()
        ),
        Err(e) => format!("{}: {e}", candidate.display()),
    };
    assert!(
        std::env::var("UPRIGHT_REQUIRE_PYTHON").as_deref() != Ok("1"),
        "UPRIGHT_REQUIRE_PYTHON=1 but no Python for the independent check: {why}"
    );
    eprintln!(
        "skipped: {why} (set UPRIGHT_PYTHON to a Python with \
         `pip install mcap mcap-ros2-support jsonschema`)"
    );
    None
}
