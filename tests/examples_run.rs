//! The custom-plugin examples build, run a scenario that selects their plugin by
//! name, and the plugin's signals appear in the recorded output.

use std::path::PathBuf;
use std::process::Command;

/// `cargo test` builds the examples next to the binaries.
fn example(name: &str) -> PathBuf {
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_upright"));
    bin.parent()
        .expect("target dir")
        .join("examples")
        .join(name)
}

fn run_example(name: &str) -> (String, PathBuf, tempfile::TempDir) {
    let dir = tempfile::tempdir().expect("tempdir");
    let exe = example(name);
    assert!(exe.exists(), "{} not built", exe.display());
    let out = Command::new(&exe)
        .current_dir(dir.path())
        .output()
        .expect("run example");
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "{name} failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out_dir = dir.path().join("out").join(name);
    (stdout, out_dir, dir)
}

fn header(out_dir: &std::path::Path) -> Vec<String> {
    let csv = std::fs::read_to_string(out_dir.join("signals.csv")).expect("signals.csv");
    csv.lines()
        .next()
        .unwrap_or("")
        .split(',')
        .map(str::to_string)
        .collect()
}

#[test]
fn custom_reflex_activation_is_recorded() {
    let (stdout, out_dir, _keep) = run_example("custom_reflex");
    assert!(stdout.contains("freeze.activation recorded"), "{stdout}");
    let cols = header(&out_dir);
    assert!(cols.iter().any(|c| c == "freeze.activation"), "{cols:?}");
    let ts = upright_core::TimeSeries::read_csv(
        &std::fs::read_to_string(out_dir.join("signals.csv")).expect("csv"),
    )
    .expect("parse");
    let act = ts.column("freeze.activation").expect("column");
    assert!(act.iter().any(|&a| a > 0.0), "the reflex never activated");
}

#[test]
fn custom_indicator_tau_is_recorded() {
    let (stdout, out_dir, _keep) = run_example("custom_indicator");
    assert!(stdout.contains("energy.tau recorded"), "{stdout}");
    let cols = header(&out_dir);
    assert!(cols.iter().any(|c| c == "energy.tau"), "{cols:?}");
    assert!(cols.iter().any(|c| c == "energy.rate_rms"), "{cols:?}");
}

/// Every scenario shipped in `examples/` and its subfolders parses and validates
/// (the plugins it names may come from an example binary, so it is not built here).
#[test]
fn example_scenarios_parse() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples");
    let mut dirs = vec![root];
    let mut n = 0;
    while let Some(dir) = dirs.pop() {
        for e in std::fs::read_dir(&dir).expect("examples/") {
            let path = e.expect("entry").path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|x| x == "ron") {
                upright_core::Scenario::from_file(&path)
                    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                n += 1;
            }
        }
    }
    assert!(n >= 10, "only {n} example scenarios found");
}
