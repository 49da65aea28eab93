//! The experiment runner: results independent of the thread count, resumable from a
//! journal cut short, shardable and mergeable, `--quick` smaller than the full form.
//! Uses the physics-free `synthetic` robot so it runs in seconds.

use std::path::Path;

use upright::experiment::{ExperimentOptions, merge, run_experiment};
use upright_core::Scenario;

const SCENARIO: &str = r#"Scenario(
    name: "runner_test",
    robot: (type: "synthetic"),
    indicators: [(id: "tilt", type: "tilt_threshold", config: (gyro_limit: 0.6))],
    reflexes: [(id: "stop", type: "stop_walk", config: (indicator: "tilt"))],
    duration: 10.0,
    seed: 5,
    experiment: (
        kind: Falls,
        conditions: [
            (name: "no reaction", reflexes: []),
            (name: "stop walk"),
            (name: "forced stop", forced_reflex: (reflex: "stop", before: 0.096)),
        ],
        speeds: [(0.5, 0.0, 0.0), (0.25, 0.0, 0.5)],
        pushes: (points: ["trunk_front", "trunk_left"], impulses: Range(from: 0.5, to: 4.0, step: 0.5),
                 phases: [Double, SingleLeft, SingleRight]),
        repetitions: 2,
        warmup: 4.0,
        trial_duration: 4.0,
        undisturbed: 5.0,
        quick: (repetitions: 1, impulses: List([1.0, 3.0]), speeds: [(0.5, 0.0, 0.0)]),
    ),
)"#;

fn scenario(dir: &Path) -> Scenario {
    let path = dir.join("runner_test.ron");
    std::fs::write(&path, SCENARIO).expect("write scenario");
    Scenario::from_file(&path).expect("scenario")
}

fn opts(out: &Path, threads: usize) -> ExperimentOptions {
    ExperimentOptions {
        out_dir: Some(out.to_path_buf()),
        threads: Some(threads),
        ..ExperimentOptions::default()
    }
}

/// Asserts two result lists are equal without printing thousands of lines.
fn assert_same(
    a: &[upright::experiment::trial::TrialResult],
    b: &[upright::experiment::trial::TrialResult],
) {
    assert_eq!(a.len(), b.len(), "different trial counts");
    let diff: Vec<usize> = a
        .iter()
        .zip(b)
        .filter(|(x, y)| x != y)
        .map(|(x, _)| x.trial)
        .collect();
    assert!(
        diff.is_empty(),
        "{} trials differ, first: {:?}",
        diff.len(),
        &diff[..diff.len().min(5)]
    );
}

/// Asserts two files are equal without printing them.
fn assert_same_file(a: &Path, b: &Path) {
    assert!(
        read(a) == read(b),
        "{} and {} differ",
        a.display(),
        b.display()
    );
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn results_do_not_depend_on_thread_count() {
    let dir = tempfile::tempdir().expect("tempdir");
    let s = scenario(dir.path());
    let a = run_experiment(&s, &opts(&dir.path().join("t1"), 1)).expect("1 thread");
    let b = run_experiment(&s, &opts(&dir.path().join("t2"), 2)).expect("2 threads");
    assert_same(&a.results, &b.results);
    assert_same_file(
        &dir.path().join("t1/trials.csv"),
        &dir.path().join("t2/trials.csv"),
    );
    assert!(
        a.summary.to_json() == b.summary.to_json(),
        "summaries differ"
    );
    // 3 conditions × 2 speeds × (1 undisturbed + 2 points × 8 impulses × 3 phases × 2 reps)
    assert_eq!(a.results.len(), 3 * 2 * (1 + 2 * 8 * 3 * 2));
    assert!(
        a.results.iter().any(|r| r.fell),
        "the largest pushes must fell the double"
    );
    assert!(a.results.iter().any(|r| !r.fell));
}

#[test]
fn an_interrupted_journal_resumes_to_the_same_results() {
    let dir = tempfile::tempdir().expect("tempdir");
    let s = scenario(dir.path());
    let whole = run_experiment(&s, &opts(&dir.path().join("whole"), 2)).expect("whole");
    // Simulate a kill: keep the header and 40 trials, then half a line.
    let cut = dir.path().join("cut");
    std::fs::create_dir_all(&cut).expect("dir");
    let journal = read(&dir.path().join("whole/trials.jsonl"));
    let mut lines: Vec<&str> = journal.lines().take(41).collect();
    let torn = &journal.lines().nth(41).expect("line")[..20];
    lines.push(torn);
    std::fs::write(cut.join("trials.jsonl"), lines.join("\n")).expect("write");
    let resumed = run_experiment(&s, &opts(&cut, 2)).expect("resume");
    assert_eq!(resumed.ran_now, whole.results.len() - 40);
    assert_same(&resumed.results, &whole.results);
    assert_same_file(
        &cut.join("trials.csv"),
        &dir.path().join("whole/trials.csv"),
    );
    // Running again finds everything done.
    let again = run_experiment(&s, &opts(&cut, 2)).expect("again");
    assert_eq!(again.ran_now, 0);
}

#[test]
fn shards_merge_to_the_whole() {
    let dir = tempfile::tempdir().expect("tempdir");
    let s = scenario(dir.path());
    let whole = run_experiment(&s, &opts(&dir.path().join("whole"), 1)).expect("whole");
    let mut dirs = Vec::new();
    for k in 1..=3 {
        let d = dir.path().join(format!("shard{k}"));
        let o = ExperimentOptions {
            shard: (k, 3),
            ..opts(&d, 1)
        };
        let r = run_experiment(&s, &o).expect("shard");
        assert!(r.results.iter().all(|t| t.trial % 3 == k - 1));
        dirs.push(d);
    }
    let merged_dir = dir.path().join("merged");
    let summary = merge(&s, &dirs, &merged_dir, false).expect("merge");
    assert_eq!(summary.trials, whole.summary.trials);
    assert_same_file(
        &merged_dir.join("trials.csv"),
        &dir.path().join("whole/trials.csv"),
    );
    // Missing shards are reported.
    let e = merge(&s, &dirs[..2], &dir.path().join("partial"), false).expect_err("missing shard");
    assert!(e.to_string().contains("missing"), "{e}");
    // Shards of another seed are refused, and merge with that seed when it is given.
    let mut reseeded = Vec::new();
    for k in 1..=3 {
        let d = dir.path().join(format!("seed9-shard{k}"));
        let o = ExperimentOptions {
            shard: (k, 3),
            seed: Some(9),
            ..opts(&d, 1)
        };
        run_experiment(&s, &o).expect("reseeded shard");
        reseeded.push(d);
    }
    let e = merge(&s, &reseeded, &dir.path().join("wrong"), false).expect_err("other seed");
    assert!(e.to_string().contains("another experiment"), "{e}");
    let mut s9 = s.clone();
    s9.seed = 9;
    let summary9 = merge(&s9, &reseeded, &dir.path().join("seed9"), false).expect("merge seed 9");
    assert_eq!(summary9.seed, 9);
}

#[test]
fn quick_is_smaller_and_journals_do_not_mix() {
    let dir = tempfile::tempdir().expect("tempdir");
    let s = scenario(dir.path());
    let out = dir.path().join("q");
    let quick = run_experiment(
        &s,
        &ExperimentOptions {
            quick: true,
            ..opts(&out, 2)
        },
    )
    .expect("quick");
    assert_eq!(quick.results.len(), 3 * (1 + 2 * 2 * 3));
    let e = run_experiment(&s, &opts(&out, 2))
        .err()
        .expect("journal of the quick run");
    assert!(e.to_string().contains("another experiment"), "{e}");
    for f in ["trials.csv", "detections.csv", "summary.json", "falls.png"] {
        assert!(out.join(f).exists(), "{f}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&read(&out.join("summary.json"))).expect("json");
    for key in [
        "working_point_impulse_ns",
        "falls_no_reaction_at_wp",
        "falls_reflexes_at_wp",
        "prevented_share_at_wp",
    ] {
        assert!(summary.get(key).is_some(), "{key} missing");
    }
}
