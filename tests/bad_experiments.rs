//! Bad experiment sections are refused by `upright check` with the field and the
//! value, never a panic or an allocation that aborts, and never a sweep that runs and
//! reports a silently wrong figure.

mod common;

use common::check_text;

/// A Falls experiment on the physics-free double with `pushes` and `conditions`.
fn scenario(pushes: &str, conditions: &str) -> String {
    format!(
        r#"Scenario(
    name: "bad",
    robot: (type: "synthetic"),
    sensors: [(id: "fusion", type: "attitude_fusion")],
    indicators: [(id: "tilt", type: "tilt_threshold")],
    reflexes: [(id: "slow", type: "slow_down", config: (indicator: "tilt"))],
    duration: 10.0,
    experiment: (
        kind: Falls,
        conditions: {conditions},
        speeds: [(0.5, 0.0, 0.0)],
        pushes: {pushes},
        repetitions: 1,
        warmup: 2.0,
        trial_duration: 2.0,
    ),
)"#
    )
}

const PUSHES: &str = r#"(points: ["trunk_front"], impulses: List([0.3]), phases: [Double])"#;
const CONDITIONS: &str = r#"[(name: "none", reflexes: []), (name: "slow")]"#;

fn refused(text: &str, says: &[&str]) {
    let (status, err) = check_text(text);
    assert_eq!(status, 1, "not refused (status {status}): {err}");
    assert!(err.contains("s.ron"), "the file is not named: {err}");
    for s in says {
        assert!(err.contains(s), "{s:?} missing in: {err}");
    }
}

#[test]
fn the_base_scenario_passes() {
    let (status, err) = check_text(&scenario(PUSHES, CONDITIONS));
    assert_eq!(status, 0, "{err}");
}

#[test]
fn impulse_ranges_without_a_positive_step_or_with_too_many_levels_are_refused() {
    let p = |r: &str| format!(r#"(points: ["trunk_front"], impulses: {r}, phases: [Double])"#);
    refused(
        &scenario(&p("Range(from: 0.05, to: 0.9, step: 0.0)"), CONDITIONS),
        &["impulses.step", "0"],
    );
    refused(
        &scenario(&p("Range(from: 0.05, to: 0.9, step: -0.1)"), CONDITIONS),
        &["impulses.step"],
    );
    refused(
        &scenario(&p("Range(from: 0.05, to: 0.9, step: 1e-12)"), CONDITIONS),
        &["impulse levels", "10000"],
    );
    refused(
        &scenario(&p("Range(from: 0.9, to: 0.05, step: 0.1)"), CONDITIONS),
        &["no impulse level"],
    );
    refused(
        &scenario(&p("Range(from: 0.1, to: inf, step: 0.1)"), CONDITIONS),
        &["impulses.to"],
    );
}

#[test]
fn absurd_impulses_and_non_finite_phases_are_refused() {
    refused(
        &scenario(
            r#"(points: ["trunk_front"], impulses: List([0.3, 1e24]), phases: [Double])"#,
            CONDITIONS,
        ),
        &["impulses", "1e24"],
    );
    refused(
        &scenario(
            r#"(points: ["trunk_front"], impulses: List([0.3]), phases: [Phase(NaN)])"#,
            CONDITIONS,
        ),
        &["phases[0]", "NaN"],
    );
    refused(
        &scenario(
            r#"(points: ["trunk_front"], impulses: List([0.3]), phases: [Phase(7.0)])"#,
            CONDITIONS,
        ),
        &["phases[0]"],
    );
}

#[test]
fn duplicate_condition_names_are_refused() {
    refused(
        &scenario(PUSHES, r#"[(name: "a", reflexes: []), (name: "a")]"#),
        &["conditions[1].name", "unique"],
    );
}

#[test]
fn a_forced_reflex_of_a_condition_must_exist() {
    refused(
        &scenario(
            PUSHES,
            r#"[(name: "none", reflexes: []),
                (name: "forced", forced_reflex: (reflex: "stop", before: 0.1))]"#,
        ),
        &["forced_reflex", "\"stop\"", "slow"],
    );
}

#[test]
fn a_factor_level_given_twice_is_refused() {
    refused(
        &scenario(
            r#"(points: ["trunk_front", "trunk_left", "trunk_front"], impulses: List([0.3]), phases: [Double])"#,
            CONDITIONS,
        ),
        &["points[2]", "points[0]", "trunk_front", "merge"],
    );
    refused(
        &scenario(
            r#"(points: ["trunk_front"], impulses: List([0.3, 0.4, 0.3]), phases: [Double])"#,
            CONDITIONS,
        ),
        &["impulses[2]", "0.3"],
    );
    refused(
        &scenario(
            r#"(points: ["trunk_front"], impulses: List([0.3]), phases: [Double, SingleLeft, Double])"#,
            CONDITIONS,
        ),
        &["phases[2]", "Double"],
    );
    let two_speeds = scenario(PUSHES, CONDITIONS).replace(
        "speeds: [(0.5, 0.0, 0.0)]",
        "speeds: [(0.5, 0.0, 0.0), (0.5, 0.0, 0.0)]",
    );
    refused(&two_speeds, &["speeds[1]"]);
    // The small version is checked as well.
    let quick = scenario(PUSHES, CONDITIONS).replace(
        "trial_duration: 2.0,",
        r#"trial_duration: 2.0, quick: (points: ["trunk_left", "trunk_left"]),"#,
    );
    refused(&quick, &["quick.points[1]"]);
}

#[test]
fn sweep_variants_must_not_take_another_plugins_id() {
    let sweep = |base: &str| {
        scenario(PUSHES, CONDITIONS).replace(
            "kind: Falls,",
            &format!(
                r#"kind: Falls, indicator_sweeps: [(base: (id: "{base}", type: "tilt_threshold"), vary: [("tilt_limit_deg", [10.0, 20.0])])],"#
            ),
        )
    };
    let (status, err) = check_text(&sweep("t"));
    assert_eq!(status, 0, "{err}");
    // Its variants are `tilt-0`, `tilt-1`: the scenario's indicator `tilt` is not one
    // of them, but a plugin named like a variant is.
    let clash = sweep("tilt").replace(
        r#"reflexes: [(id: "slow""#,
        r#"reflexes: [(id: "tilt-1", type: "stop_walk", config: (indicator: "tilt")), (id: "slow""#,
    );
    refused(&clash, &["\"tilt-1\"", "already used"]);
    // Two sweeps of one id would name their variants alike.
    let twice = sweep("t").replace(
        "indicator_sweeps: [",
        r#"indicator_sweeps: [(base: (id: "t", type: "tilt_threshold"), vary: [("gyro_limit", [1.0])]), "#,
    );
    refused(&twice, &["indicator_sweeps.id[1]", "\"t\""]);
}

#[test]
fn experiments_too_large_to_run_are_refused_with_the_figure() {
    refused(
        &scenario(PUSHES, CONDITIONS).replace("repetitions: 1,", "repetitions: 4000000000,"),
        &["repetitions", "8.000e9 trials", "at most 1e7"],
    );
    refused(
        &scenario(PUSHES, CONDITIONS).replace("trial_duration: 2.0,", "trial_duration: 1e300,"),
        &["trial_duration", "1e300"],
    );
    let values: Vec<String> = (0..101).map(|k| format!("{}.0", 10 + k)).collect();
    let values = values.join(", ");
    let sweep = scenario(PUSHES, CONDITIONS).replace(
        "kind: Falls,",
        &format!(
            r#"kind: Falls, indicator_sweeps: [(base: (id: "t", type: "tilt_threshold"), vary: [("tilt_limit_deg", [{values}]), ("gyro_limit", [{values}])])],"#
        ),
    );
    refused(&sweep, &["1.020e4 variants", "at most 10000"]);
}

/// An optional struct spelled `Some((…))` in a plugin's config, in a condition and in
/// the scenario's own reflex list, is refused with the place and a hint naming the
/// spellings RON takes; the spelling without `Some` passes.
#[test]
fn some_of_a_struct_in_a_plugin_config_gets_a_hint() {
    let pushes = r#"(points: ["trunk_left"], impulses: List([0.3]), phases: [Double])"#;
    let cond = |config: &str| {
        format!(
            r#"[(name: "stop", reflexes: [(id: "stop", type: "stop_walk", config: (indicator: "tilt", {config}))])]"#
        )
    };
    refused(
        &scenario(pushes, &cond("placement: Some((gain: (0.0, 1.0)))")),
        &[
            "s.ron:",
            "stop_walk",
            "Expected identifier",
            "`Some(field: …)`",
        ],
    );
    let (code, err) = check_text(&scenario(pushes, &cond("placement: (gain: (0.0, 1.0))")));
    assert_eq!(code, 0, "{err}");
    let single = scenario(pushes, &cond("")).replace(
        r#"(id: "slow", type: "slow_down", config: (indicator: "tilt"))"#,
        r#"(id: "stop", type: "stop_walk", config: (placement: Some((gain: (0.0, 1.0)))))"#,
    );
    assert!(
        single.contains("Some((gain"),
        "the scenario's reflex list was edited"
    );
    refused(
        &single,
        &["s.ron:6:", "Expected identifier", "without `Some`"],
    );
}
