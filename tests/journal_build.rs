//! A journal written by another build of upright (another `build` in its header, or
//! none: an older upright) is refused while trials are left to run, read back with a
//! warning and nothing rerun once complete, and shards of different builds merge with a
//! warning. Uses the physics-free `synthetic` robot so it runs in seconds.

mod common;

use std::path::Path;

use upright::experiment::{ExperimentOptions, run_experiment};
use upright_core::Scenario;

const SCENARIO: &str = r#"Scenario(
    name: "build_test",
    robot: (type: "synthetic"),
    indicators: [(id: "tilt", type: "tilt_threshold", config: (gyro_limit: 0.6))],
    reflexes: [(id: "stop", type: "stop_walk", config: (indicator: "tilt"))],
    duration: 10.0,
    seed: 3,
    experiment: (
        kind: Falls,
        conditions: [(name: "no reaction", reflexes: []), (name: "stop walk")],
        speeds: [(0.5, 0.0, 0.0)],
        pushes: (points: ["trunk_front"], impulses: List([1.0, 3.0]), phases: [Double, SingleLeft]),
        repetitions: 2,
        warmup: 2.0,
        trial_duration: 2.0,
    ),
)"#;

/// A build fingerprint no real build has.
const OTHER: &str = "0123456789abcdef";

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Writes the scenario into `dir` and runs it into `dir/whole`; returns the scenario
/// and the build fingerprint in the journal's header (this build's).
fn whole_run(dir: &Path) -> (Scenario, String) {
    let path = dir.join("build_test.ron");
    std::fs::write(&path, SCENARIO).expect("write scenario");
    let s = Scenario::from_file(&path).expect("scenario");
    let o = run_experiment(&s, &opts(&dir.join("whole"))).expect("whole run");
    assert_eq!(o.results.len(), 16);
    let journal = read(&dir.join("whole/trials.jsonl"));
    let header: serde_json::Value =
        serde_json::from_str(journal.lines().next().expect("header")).expect("json");
    let build = header["build"].as_str().expect("a build in the header");
    assert_eq!(build.len(), 16, "{build}");
    (s, build.to_string())
}

fn opts(out: &Path) -> ExperimentOptions {
    ExperimentOptions {
        out_dir: Some(out.to_path_buf()),
        threads: Some(1),
        ..ExperimentOptions::default()
    }
}

/// Copies the journal of `from` into a new directory `to`, its header's `build` set to
/// `build` (removed for `None`) and its last `drop` trial lines left out; returns what
/// was written.
fn edited_copy(from: &Path, to: &Path, build: Option<&str>, drop: usize) -> String {
    let journal = read(&from.join("trials.jsonl"));
    let mut lines = journal.lines();
    let mut header: serde_json::Value =
        serde_json::from_str(lines.next().expect("header")).expect("json");
    let obj = header.as_object_mut().expect("an object");
    match build {
        Some(b) => obj.insert("build".into(), b.into()),
        None => obj.remove("build"),
    };
    let trials: Vec<&str> = lines.collect();
    let mut text = serde_json::to_string(&header).expect("json") + "\n";
    for l in &trials[..trials.len() - drop] {
        text += l;
        text += "\n";
    }
    std::fs::create_dir_all(to).expect("dir");
    std::fs::write(to.join("trials.jsonl"), &text).expect("write journal");
    text
}

/// Runs the `upright` binary in `dir`; returns its stderr, asserting it succeeded.
fn upright(dir: &Path, args: &[&str]) -> String {
    let o = common::upright(args, dir);
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "upright {args:?} failed: {stderr}");
    stderr
}

/// A run into `out`, whose journal `journal` of `theirs` lacks the last 3 trials, is
/// refused naming the journal, both builds and the counts; nothing is written.
fn assert_refused(s: &Scenario, out: &Path, journal: &str, theirs: &str, ours: &str) {
    let e = run_experiment(s, &opts(out))
        .err()
        .expect("a journal of another build with trials left is refused")
        .to_string();
    for part in [
        out.join("trials.jsonl").display().to_string(),
        theirs.to_string(),
        format!("this build (build {ours})"),
        "13 trials are finished in it and 3 remain".into(),
        "mix trials of two builds".into(),
        "another --out".into(),
    ] {
        assert!(e.contains(&part), "{part:?} not in: {e}");
    }
    assert_eq!(read(&out.join("trials.jsonl")), journal, "journal changed");
    let files: Vec<_> = std::fs::read_dir(out).expect("dir").collect();
    assert_eq!(files.len(), 1, "files written before the refusal");
}

/// A complete journal in `dir/out` of `theirs` is read back by the binary: a warning
/// naming both builds, nothing rerun (the journal unchanged), the outputs those of the
/// original run.
fn assert_read_back(dir: &Path, journal: &str, theirs: &str, ours: &str) {
    let stderr = upright(dir, &["run", "build_test.ron", "--out", "out"]);
    for part in [
        theirs.to_string(),
        format!("this build (build {ours})"),
        "nothing was rerun".into(),
        "fresh --out".into(),
    ] {
        assert!(stderr.contains(&part), "{part:?} not in: {stderr}");
    }
    assert_eq!(stderr.matches("warning").count(), 1, "{stderr}");
    assert_eq!(
        read(&dir.join("out/trials.jsonl")),
        journal,
        "journal changed"
    );
    for f in ["trials.csv", "summary.json"] {
        assert!(
            read(&dir.join("out").join(f)) == read(&dir.join("whole").join(f)),
            "{f} differs from the original run's"
        );
    }
}

#[test]
fn another_build_with_trials_left_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (s, ours) = whole_run(dir.path());
    let out = dir.path().join("out");
    let journal = edited_copy(&dir.path().join("whole"), &out, Some(OTHER), 3);
    assert_refused(&s, &out, &journal, &format!("build {OTHER}"), &ours);
}

#[test]
fn another_build_complete_is_read_back_with_a_warning() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (_, ours) = whole_run(dir.path());
    let journal = edited_copy(
        &dir.path().join("whole"),
        &dir.path().join("out"),
        Some(OTHER),
        0,
    );
    assert_read_back(dir.path(), &journal, &format!("build {OTHER}"), &ours);
}

#[test]
fn a_header_without_build_is_another_build() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (s, ours) = whole_run(dir.path());
    let whole = dir.path().join("whole");
    let out = dir.path().join("out");
    let journal = edited_copy(&whole, &out, None, 3);
    assert_refused(&s, &out, &journal, "an older upright", &ours);
    let journal = edited_copy(&whole, &out, None, 0);
    assert_read_back(dir.path(), &journal, "an older upright", &ours);
}

#[test]
fn shards_of_different_builds_merge_with_a_warning() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (s, ours) = whole_run(dir.path());
    for k in 1..=2 {
        let o = ExperimentOptions {
            shard: (k, 2),
            ..opts(&dir.path().join(format!("shard{k}")))
        };
        run_experiment(&s, &o).expect("shard");
    }
    let merge = ["merge", "build_test.ron", "shard1", "shard2", "--out"];
    let stderr = upright(dir.path(), &[&merge[..], &["same"]].concat());
    assert!(!stderr.contains("warning"), "{stderr}");
    edited_copy(
        &dir.path().join("shard2"),
        &dir.path().join("shard2"),
        Some(OTHER),
        0,
    );
    let stderr = upright(dir.path(), &[&merge[..], &["mixed"]].concat());
    for part in [
        "different builds".to_string(),
        format!("shard1 (build {ours})"),
        format!("shard2 (build {OTHER})"),
    ] {
        assert!(stderr.contains(&part), "{part:?} not in: {stderr}");
    }
    assert!(
        read(&dir.path().join("mixed/trials.csv")) == read(&dir.path().join("whole/trials.csv")),
        "merged trials.csv differs from the whole run's"
    );
}
