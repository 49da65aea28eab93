//! The attitude models shipped for Jupp (`robots/data/jupp_attitude_model.ron`) and the
//! OP3 (`robots/data/op3_attitude_model.ron`): `upright learn` with the built-in
//! learning scenario and `scenarios/learn_op3.ron` reproduces each byte for byte,
//! and with Jupp's the `attitude` indicator stays quiet on undisturbed walking at the
//! speeds the experiments use.
//!
//! They take minutes, so the README's test command skips them; `.ci/run` runs them
//! (`cargo test --release --test shipped_model -- --ignored`).

use std::path::PathBuf;
use std::process::Command;

use upright::attitude_quality::{ModelChoice, QualityOptions, measure_speed};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `upright learn` (on the learning scenario `scenario`, or the built-in one) writes
/// the shipped model `shipped` byte for byte.
fn learn_reproduces(scenario: Option<&str>, shipped: &str) {
    let dir = std::env::temp_dir().join(format!(
        "upright_shipped_{}_{}",
        std::process::id(),
        scenario.unwrap_or("default").replace('/', "_")
    ));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let out = dir.join("model.ron");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_upright"));
    cmd.current_dir(repo()).arg("learn");
    if let Some(s) = scenario {
        cmd.arg(s);
    }
    let status = cmd
        .arg("--out")
        .arg(&out)
        .output()
        .expect("run upright learn");
    assert!(
        status.status.success(),
        "upright learn failed: {}",
        String::from_utf8_lossy(&status.stderr)
    );
    let learned = std::fs::read(&out).expect("learned model");
    let shipped_bytes = std::fs::read(repo().join(shipped)).expect("shipped model");
    let same = learned == shipped_bytes;
    if !same {
        // Keep the learned file for a diff.
        eprintln!("learned model left at {}", out.display());
    } else {
        let _ = std::fs::remove_dir_all(&dir);
    }
    assert!(
        same,
        "upright learn no longer reproduces {shipped}: re-learn it (`upright learn {} --out \
         {shipped}`) if the change to the robot, the fusion or the learner is intended",
        scenario.unwrap_or("")
    );
}

#[test]
#[ignore = "long reproduction (minutes; both tests of this file about 3 min on 2 cores): run with --ignored, as .ci/run does"]
fn upright_learn_reproduces_the_shipped_model_exactly() {
    learn_reproduces(None, "robots/data/jupp_attitude_model.ron");
}

#[test]
#[ignore = "long reproduction (about 10 min on 2 cores: 3600 s of walking): run with --ignored, as .ci/run does"]
fn upright_learn_reproduces_the_shipped_op3_model_exactly() {
    learn_reproduces(
        Some("scenarios/learn_op3.ron"),
        "robots/data/op3_attitude_model.ron",
    );
}

/// Undisturbed walking at the speeds of the experiments: the share of ticks with
/// τ > 0.5 stays small (measured values are in the closing note of issue 4, from
/// `cargo run --release --example attitude_quality`).
#[test]
#[ignore = "long reproduction (minutes): run with --ignored, as .ci/run does"]
fn shipped_model_keeps_false_alarms_low_at_the_experiment_speeds() {
    let opts = QualityOptions {
        model: ModelChoice::Default,
        settle_s: 20.0,
        measure_s: 20.0,
        ..QualityOptions::default()
    };
    let speeds = [
        [0.5, 0.0, 0.0],
        [0.25, 0.0, 0.0],
        [-0.3, 0.0, 0.0],
        [0.0, 0.25, 0.0],
        [0.0, 0.0, 0.5],
    ];
    let mut report = String::new();
    let mut worst: f64 = 0.0;
    for (k, v) in speeds.iter().enumerate() {
        let q = measure_speed(*v, 1000 + k as u64, &opts).expect("measurement");
        assert!(q.fell_at.is_none(), "fell walking at {v:?}");
        let fa = q.false_alarm_rate();
        report.push_str(&format!("{v:?}: {:.2}%\n", 100.0 * fa));
        worst = worst.max(fa);
    }
    assert!(worst < 0.02, "false-alarm rate above 2%:\n{report}");
}
