//! Bad values given on the command line or in a scenario's run settings: refused up
//! front with the figure at fault, or handled without a panic (exit status 101) or an
//! abort (134); a closed or full standard output ends the command quietly.

mod common;

use std::process::{Command, Stdio};

use common::{check_text, upright};

fn single_run(settings: &str) -> String {
    format!(
        r#"Scenario(
    name: "single",
    robot: (type: "synthetic"),
    indicators: [(id: "tilt", type: "tilt_threshold")],
    {settings}
)"#
    )
}

#[test]
fn control_ticks_that_cannot_finish_are_refused() {
    let (status, err) = check_text(&single_run(
        "duration: 2.0, control_dt: 1e-300, physics_dt: 1e-300,",
    ));
    assert_eq!(status, 1, "{err}");
    assert!(
        err.contains("control_dt") && err.contains("1e-300"),
        "{err}"
    );
    let (status, err) = check_text(&single_run(
        "duration: 1e12, control_dt: 0.012, physics_dt: 0.001,",
    ));
    assert_eq!(status, 1, "{err}");
    assert!(
        err.contains("duration") && err.contains("control ticks"),
        "{err}"
    );
}

#[test]
fn a_run_whose_recording_would_not_fit_in_memory_is_refused_with_the_figure() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("s.ron"), single_run("duration: 1e6,")).expect("write");
    let out = upright(&["run", "s.ron", "--out", "o"], dir.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("GB") && err.contains("duration"), "{err}");
    assert!(!dir.path().join("o").exists(), "nothing is written");
}

#[test]
fn an_absurd_push_is_refused() {
    let (status, err) = check_text(&single_run(
        r#"disturbances: [Push(at: 1.0, point: "trunk_front", impulse: 1e24)], duration: 2.0,"#,
    ));
    assert_eq!(status, 1, "{err}");
    assert!(err.contains("disturbances[0].impulse"), "{err}");
}

#[test]
fn learn_refuses_a_sequence_length_that_is_not_a_length() {
    let dir = tempfile::tempdir().expect("tempdir");
    for d in ["inf", "NaN", "0", "-5"] {
        let arg = format!("--duration={d}");
        let out = upright(&["learn", &arg, "--out", "m.ron"], dir.path());
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "--duration {d}: {err}");
        assert!(err.contains("--duration"), "{err}");
    }
}

#[test]
fn a_closed_or_full_stdout_ends_quietly_without_a_panic() {
    // A reader that has gone away: the pipe's read end is closed before the
    // command starts, so its first write fails (as in `upright list | head` once
    // `head` has exited).
    let (reader, writer) = std::io::pipe().expect("pipe");
    drop(reader);
    let out = Command::new(env!("CARGO_BIN_EXE_upright"))
        .args(["list", "--configs"])
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .expect("run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(74), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    // A full device.
    if let Ok(full) = std::fs::File::create("/dev/full") {
        let out = Command::new(env!("CARGO_BIN_EXE_upright"))
            .arg("list")
            .stdout(full)
            .output()
            .expect("run");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(74), "{err}");
        assert!(
            err.contains("standard output") && !err.contains("panicked"),
            "{err}"
        );
    }
}

#[test]
fn more_threads_than_cores_are_capped_and_said_once() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(
        dir.path().join("s.ron"),
        r#"Scenario(
    name: "threads",
    robot: (type: "synthetic"),
    indicators: [(id: "tilt", type: "tilt_threshold")],
    duration: 10.0,
    experiment: (
        kind: Falls,
        speeds: [(0.5, 0.0, 0.0)],
        pushes: (points: ["trunk_front"], impulses: List([0.3]), phases: [Double]),
        repetitions: 2,
        warmup: 1.0,
        trial_duration: 1.0,
    ),
)"#,
    )
    .expect("write");
    let out = upright(
        &["run", "s.ron", "--threads", "100000", "--out", "o"],
        dir.path(),
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert_eq!(
        err.matches("--threads 100000 is more than").count(),
        1,
        "{err}"
    );
}
