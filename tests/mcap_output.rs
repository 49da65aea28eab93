//! `run.mcap` read back by an independent reader: `tests/fixtures/mcap/read_run.py`
//! (the Python `mcap` reader and `jsonschema`, nothing of upright's) decodes every
//! channel, schema and message, validates each message against its schema and
//! compares `/signals` with `signals.csv` value by value.
//!
//! Three sources: a simulated run (`tests/fixtures/mcap/push_walk.ron`, with the 3D
//! scene), an experiment's example trials (`--quick --mcap`), and a replayed ROS 2
//! bag (`upright replay`, signals only). The Python interpreter:
//! [`upright_test_support::independent_python`].

use std::path::{Path, PathBuf};
use std::process::Command;

use upright_test_support::cli::arg as s;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn upright(args: &[&str]) -> String {
    upright_test_support::cli::run_upright(env!("CARGO_BIN_EXE_upright"), &repo(), args)
}

/// Runs the independent reader on `dir/run.mcap` against `dir/signals.csv` and
/// returns its report (`topic schema messages` lines).
fn read_back(python: &Path, dir: &Path) -> String {
    let out = Command::new(python)
        .arg(repo().join("tests/fixtures/mcap/read_run.py"))
        .arg(dir.join("run.mcap"))
        .arg(dir.join("signals.csv"))
        .output()
        .expect("run read_run.py");
    let report = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "read_run.py on {}: {report}{}",
        dir.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    report
}

#[test]
fn a_simulated_run_reads_back_with_its_scene() {
    let Some(python) = upright_test_support::independent_python(&["mcap", "jsonschema"]) else {
        return;
    };
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("run");
    upright(&[
        "run",
        "tests/fixtures/mcap/push_walk.ron",
        "--mcap",
        "--out",
        s(&out),
    ]);
    let report = read_back(&python, &out);
    for line in [
        "/signals upright.Signals 417",
        "/tf foxglove.FrameTransforms 417",
        "/scene foxglove.SceneUpdate 417",
        "/scene/robot foxglove.SceneUpdate 1",
    ] {
        assert!(report.contains(line), "expected {line:?} in\n{report}");
    }
}

#[test]
fn the_outputs_are_unchanged_by_writing_mcap() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let fixture = "tests/fixtures/mcap/push_walk.ron";
    upright(&["run", fixture, "--out", s(&a)]);
    upright(&["run", fixture, "--mcap", "--out", s(&b)]);
    assert!(!a.join("run.mcap").exists() && b.join("run.mcap").exists());
    for f in ["signals.csv", "summary.json"] {
        let x = std::fs::read(a.join(f)).expect("a");
        let y = std::fs::read(b.join(f)).expect("b");
        assert!(x == y, "{f} differs with --mcap");
    }
}

#[test]
fn an_experiments_example_trials_and_a_replayed_bag_read_back() {
    let Some(python) = upright_test_support::independent_python(&["mcap", "jsonschema"]) else {
        return;
    };
    let dir = tempfile::tempdir().expect("tempdir");
    let exp = dir.path().join("exp");
    upright(&[
        "run",
        "scenarios/demo.ron",
        "--quick",
        "--mcap",
        "--threads",
        "2",
        "--out",
        s(&exp),
    ]);
    let example = exp.join("example").join("0");
    let report = read_back(&python, &example);
    assert!(
        report.contains("/scene/robot foxglove.SceneUpdate 1"),
        "{report}"
    );

    let replayed = dir.path().join("replay");
    let summary = upright(&[
        "replay",
        "tests/fixtures/ros2_bag/jupp_walk.mcap",
        "--scenario",
        "scenarios/replay.ron",
        "--out",
        s(&replayed),
    ]);
    assert!(summary.contains("source: "), "{summary}");
    let report = read_back(&python, &replayed);
    assert!(report.contains("/signals upright.Signals 251"), "{report}");
    assert!(!report.contains("/tf"), "a replay draws no body: {report}");
}
