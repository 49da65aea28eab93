//! Every shipped experiment scenario in its `--quick` form, with the paper's
//! qualitative findings asserted on our robot with the scenarios' fixed seeds:
//!
//! - `falls.ron`: the reflexes lower the fall probability at the working point (where
//!   walking without reaction falls 10% of the time);
//! - `forewarn.ron`: the attitude indicator dominates the ZMP indicator, i.e. for
//!   every ZMP setting some attitude setting warns at least as early with no more
//!   false alarms;
//! - `wall.ron`, `overspeed.ron`, `matrix.ron`: run and write their documented
//!   summaries and tables.

use std::path::{Path, PathBuf};

use serde_json::Value;
use upright::experiment::{ExperimentOptions, run_experiment};
use upright_core::Scenario;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn run_quick(name: &str, out: &Path) -> Value {
    let scenario =
        Scenario::from_file(&repo().join("scenarios").join(format!("{name}.ron"))).expect(name);
    let o = run_experiment(
        &scenario,
        &ExperimentOptions {
            out_dir: Some(out.join(name)),
            quick: true,
            threads: Some(2),
            ..ExperimentOptions::default()
        },
    )
    .expect(name);
    assert_eq!(o.summary.invalid_trials, 0, "{name}: invalid trials");
    for f in [
        "trials.csv",
        "detections.csv",
        "summary.json",
        "matrix.md",
        "matrix.csv",
    ] {
        assert!(o.out_dir.join(f).is_file(), "{name}: {f} missing");
    }
    o.summary.to_json()
}

fn temp() -> tempfile::TempDir {
    tempfile::tempdir().expect("temp dir")
}

#[test]
fn falls_quick_reflexes_lower_the_fall_probability_at_the_working_point() {
    let dir = temp();
    let s = run_quick("falls", dir.path());
    let wp = s["working_point_impulse_ns"]
        .as_f64()
        .expect("a working point");
    let none = s["falls_no_reaction_at_wp"]
        .as_f64()
        .expect("no-reaction falls");
    let reflexes = s["falls_reflexes_at_wp"].as_f64().expect("reflex falls");
    assert!(
        reflexes < none,
        "reflexes do not lower the falls at {wp} N·s: {reflexes} vs {none}"
    );
    assert!(s["prevented_share_at_wp"].as_f64().expect("share") > 0.0);
    assert!(dir.path().join("falls/falls.png").is_file());
}

#[test]
fn forewarn_quick_attitude_dominates_zmp() {
    let dir = temp();
    let s = run_quick("forewarn", dir.path());
    let curve = |id: &str| -> Vec<(f64, f64)> {
        s["curves"][id]
            .as_array()
            .unwrap_or_else(|| panic!("curve {id}"))
            .iter()
            .map(|p| {
                (
                    p["forewarn_s"].as_f64().unwrap_or(0.0),
                    p["false_alarm_rate"].as_f64().unwrap_or(1.0),
                )
            })
            .collect()
    };
    let (att, zmp) = (curve("attitude"), curve("zmp"));
    assert!(!att.is_empty() && !zmp.is_empty());
    for &(fz, az) in &zmp {
        assert!(
            att.iter().any(|&(fa, aa)| fa >= fz - 1e-9 && aa <= az),
            "no attitude setting warns as early ({fz} s) with as few false alarms ({az}) \
             as this ZMP setting; attitude curve {att:?}"
        );
    }
    assert!(s["curves"]["tilt"].is_array());
}

#[test]
fn wall_overspeed_and_matrix_quick_write_their_summaries() {
    let dir = temp();
    let wall = run_quick("wall", dir.path());
    let rows = wall["wall"].as_array().expect("wall rows");
    assert!(!rows.is_empty());
    assert!(
        rows.iter()
            .all(|r| r["angle_deg"].is_number() && r["fall_probability"].is_number())
    );
    let over = run_quick("overspeed", dir.path());
    let rows = over["overspeed"].as_array().expect("overspeed rows");
    assert!(!rows.is_empty());
    assert!(rows.iter().all(|r| r["rms_trunk_rate_deg_s"].is_number()));
    let matrix = run_quick("matrix", dir.path());
    let table = matrix["table"].as_array().expect("table");
    // 3 indicators × 3 reflex sets, each with pushes and walls.
    let conditions: std::collections::BTreeSet<&str> = table
        .iter()
        .filter_map(|r| r["condition"].as_str())
        .collect();
    assert_eq!(conditions.len(), 9, "{conditions:?}");
    assert!(table.iter().any(|r| r["disturbance"] == "wall"));
    assert!(table.iter().any(|r| r["disturbance"] == "push"));
}
