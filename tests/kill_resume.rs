//! A sweep killed with SIGKILL and restarted resumes and ends with exactly the
//! results of an uninterrupted run.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const SCENARIO: &str = r#"Scenario(
    name: "kill_test",
    robot: (type: "synthetic"),
    indicators: [(id: "tilt", type: "tilt_threshold", config: (gyro_limit: 0.6))],
    reflexes: [(id: "stop", type: "stop_walk", config: (indicator: "tilt"))],
    duration: 10.0,
    seed: 11,
    experiment: (
        kind: Falls,
        conditions: [(name: "no reaction", reflexes: []), (name: "stop walk")],
        speeds: [(0.5, 0.0, 0.0)],
        pushes: (points: ["trunk_front", "trunk_left"], impulses: Range(from: 0.25, to: 3.0, step: 0.25),
                 phases: [Double, SingleLeft, SingleRight]),
        repetitions: 8,
        warmup: 3.0,
        trial_duration: 40.0,
        stable_end: None,
        held_end: None,
    ),
)"#;

fn upright(dir: &Path, out: &str) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_upright"));
    c.args(["run", "kill_test.ron", "--out", out, "--threads", "2"])
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    c
}

fn lines(p: &Path) -> usize {
    std::fs::read_to_string(p).map_or(0, |t| t.lines().count())
}

#[test]
fn sigkill_then_resume_equals_uninterrupted() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("kill_test.ron"), SCENARIO).expect("scenario");

    let status = upright(dir.path(), "whole").status().expect("run");
    assert!(status.success());
    let total = lines(&dir.path().join("whole/trials.jsonl")) - 1;
    assert_eq!(total, 2 * 2 * 12 * 3 * 8);

    // Start, wait for some finished trials, kill -9.
    let mut child = upright(dir.path(), "killed").spawn().expect("spawn");
    let journal = dir.path().join("killed/trials.jsonl");
    let start = Instant::now();
    while lines(&journal) < 60 && start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().expect("SIGKILL");
    child.wait().expect("reap");
    let done_at_kill = lines(&journal).saturating_sub(1);
    assert!(
        done_at_kill >= 59,
        "only {done_at_kill} trials before the kill"
    );
    assert!(
        done_at_kill < total,
        "the run finished before it could be killed"
    );
    assert!(
        !dir.path().join("killed/trials.csv").exists(),
        "no half-written results"
    );

    let status = upright(dir.path(), "killed").status().expect("resume");
    assert!(status.success());
    let a = std::fs::read_to_string(dir.path().join("whole/trials.csv")).expect("whole");
    let b = std::fs::read_to_string(dir.path().join("killed/trials.csv")).expect("resumed");
    assert!(a == b, "resumed results differ from the uninterrupted run");
    let sa = std::fs::read_to_string(dir.path().join("whole/summary.json")).expect("whole");
    let sb = std::fs::read_to_string(dir.path().join("killed/summary.json")).expect("resumed");
    assert!(sa == sb, "summaries differ");
}
