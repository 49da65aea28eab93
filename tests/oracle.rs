//! The capture-point oracle reads ground truth through the core's oracle hook, is
//! marked as an oracle, and agrees with the estimated capture point on Jupp.

use std::path::Path;

use upright_core::{Run, Scenario};

#[test]
fn oracle_sees_the_truth_and_the_estimate_follows_it() {
    let s = Scenario::from_str_at(
        r#"Scenario(
    name: "oracle",
    robot: (type: "jupp"),
    sensors: [(id: "fusion", type: "attitude_fusion")],
    indicators: [
        (id: "cp", type: "capture_point"),
        (id: "oracle", type: "capture_point_oracle"),
    ],
    command: [(t: 0.0, target: (0.0, 0.0, 0.0)), (t: 3.0, target: (0.5, 0.0, 0.0))],
    disturbances: [Push(at: 7.0, point: "trunk_front", impulse: 0.6)],
    duration: 11.0,
    seed: 3,
)"#,
        Path::new("oracle.ron"),
    )
    .expect("scenario");
    let reg = upright::registry().expect("registry");
    let entry = reg
        .entries()
        .iter()
        .find(|e| e.name == "capture_point_oracle")
        .expect("registered");
    assert!(entry.oracle, "marked as an oracle");
    let mut run = Run::from_scenario(&s, reg).expect("run");
    assert!(run.pipeline().has_oracles());
    run.record(1000);
    let summary = run.run_to_end();
    let ts = run.series().expect("series");
    let t = ts.column("t").expect("t");
    let est = ts.column("cp.dynamic_stability").expect("estimate");
    let ora = ts.column("oracle.dynamic_stability").expect("oracle");
    let tau = ts.column("oracle.tau").expect("oracle tau");
    // While walking undisturbed the oracle is finite and the estimate is close.
    let mut diffs: Vec<f64> = t
        .iter()
        .zip(est.iter().zip(&ora))
        .filter(|(t, _)| **t > 4.0 && **t < 7.0)
        .map(|(_, (e, o))| (e - o).abs())
        .collect();
    assert!(
        diffs.iter().all(|d| d.is_finite()),
        "oracle and estimate finite while walking"
    );
    diffs.sort_by(f64::total_cmp);
    let median = diffs[diffs.len() / 2];
    assert!(median < 0.03, "median |estimate − oracle| = {median:.3} m");
    // The push fells the robot; the oracle's τ rises after the push.
    assert!(summary.fell, "0.6 N·s from the front fells the robot");
    let after = t
        .iter()
        .zip(&tau)
        .filter(|(t, _)| **t > 7.0)
        .map(|(_, v)| *v)
        .fold(0.0, f64::max);
    assert!(after > 0.5, "oracle τ after the push: {after}");
}
