//! A cluster without glue: an experiment run as shards by GNU parallel (the recipe of
//! docs/cluster.md), each shard taking its number from a Slurm
//! array's environment, then `upright merge` of the directory of shard directories,
//! gives the unsharded run's outputs byte for byte. Uses the physics-free `synthetic`
//! robot so it runs in seconds.
//!
//! Needs GNU parallel (`.ci/run` installs it); without it the test says so and
//! passes only outside CI (`CI` unset), so a developer without it is not blocked
//! and CI cannot skip it.

use std::path::Path;
use std::process::Command;

const SCENARIO: &str = r#"Scenario(
    name: "cluster_test",
    robot: (type: "synthetic"),
    indicators: [(id: "tilt", type: "tilt_threshold", config: (gyro_limit: 0.6))],
    reflexes: [(id: "stop", type: "stop_walk", config: (indicator: "tilt"))],
    duration: 10.0,
    seed: 11,
    experiment: (
        kind: Falls,
        conditions: [(name: "no reaction", reflexes: []), (name: "stop walk")],
        speeds: [(0.5, 0.0, 0.0)],
        pushes: (points: ["trunk_front", "trunk_left"], impulses: Range(from: 0.5, to: 3.0, step: 0.5),
                 phases: [Double, SingleLeft]),
        repetitions: 2,
        warmup: 3.0,
        trial_duration: 4.0,
    ),
)"#;

const OUTPUTS: [&str; 4] = ["trials.csv", "detections.csv", "summary.json", "matrix.csv"];

fn have_parallel() -> bool {
    Command::new("parallel")
        .arg("--version")
        .output()
        .is_ok_and(|o| {
            o.status.success() && String::from_utf8_lossy(&o.stdout).contains("GNU parallel")
        })
}

/// `upright ARGS` in `dir`, without any scheduler variables from the caller's
/// environment; its output.
fn upright(dir: &Path, args: &[&std::ffi::OsStr]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_upright"))
        .args(args)
        .current_dir(dir)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("JOB_COMPLETION_INDEX")
        .output()
        .expect("run upright")
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn gnu_parallel_shards_from_the_slurm_environment_merge_to_the_unsharded_run() {
    if !have_parallel() {
        assert!(
            std::env::var_os("CI").is_none(),
            "GNU parallel is missing in CI: .ci/run must install it"
        );
        eprintln!("SKIPPED: GNU parallel not installed (apt install parallel)");
        return;
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let scen = dir.path().join("cluster_test.ron");
    std::fs::write(&scen, SCENARIO).expect("write scenario");
    let bin = env!("CARGO_BIN_EXE_upright");

    let whole = dir.path().join("whole");
    let st = upright(
        dir.path(),
        &[
            "run".as_ref(),
            "cluster_test.ron".as_ref(),
            "--threads".as_ref(),
            "1".as_ref(),
            "--out".as_ref(),
            whole.as_os_str(),
        ],
    );
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );

    // Four Slurm array tasks of an --array=0-3 job, run side by side by parallel.
    let shards = dir.path().join("shards");
    let st = Command::new("parallel")
        .args(["--will-cite", "-j", "2", "--halt", "now,fail=1"])
        .arg(format!(
            "SLURM_ARRAY_TASK_ID={{}} SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=3 SLURM_ARRAY_TASK_COUNT=4 \
             {bin} run cluster_test.ron --threads 1 --out {}/shard-{{}}",
            shards.display()
        ))
        .args([":::", "0", "1", "2", "3"])
        .current_dir(dir.path())
        .output()
        .expect("run parallel");
    assert!(
        st.status.success(),
        "parallel failed: {}{}",
        String::from_utf8_lossy(&st.stdout),
        String::from_utf8_lossy(&st.stderr)
    );
    // Each task ran its own quarter.
    for k in 0..4 {
        let p = shards.join(format!("shard-{k}/summary.json"));
        let v: serde_json::Value = serde_json::from_slice(&read(&p)).expect("summary.json");
        assert_eq!(v["shard"], serde_json::json!([k + 1, 4]), "{}", p.display());
    }

    let merged = dir.path().join("merged");
    let merge = |out: &Path| {
        upright(
            dir.path(),
            &[
                "merge".as_ref(),
                "cluster_test.ron".as_ref(),
                shards.as_os_str(),
                "--out".as_ref(),
                out.as_os_str(),
            ],
        )
    };
    let st = merge(&merged);
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    for f in OUTPUTS {
        assert!(
            read(&whole.join(f)) == read(&merged.join(f)),
            "{f} of the merged shards differs from the unsharded run's"
        );
    }

    // A shard left out is named.
    std::fs::remove_dir_all(shards.join("shard-2")).expect("remove a shard");
    let st = merge(&dir.path().join("partial"));
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(
        !st.status.success() && err.contains("of shards 3/4"),
        "{err}"
    );
}
