//! A diverging simulation ends its trial as invalid with the reason; invalid trials
//! are counted and reported, never counted as falls or non-falls.

use std::path::Path;

use serde::{Deserialize, Serialize};
use upright::experiment::{ExperimentOptions, run_experiment};
use upright_core::config::{ConfigError, Validate};
use upright_core::synthetic_robot::{SyntheticConfig, SyntheticRobot};
use upright_core::{
    BuildContext, Disturbance, GroundTruth, MotionCommand, PluginFactory, PluginRegistration,
    RawReadings, Robot, RobotError, RobotInfo, Run, RunEnd, Scenario,
};

/// The synthetic double, except that a push of more than 2 N·s makes it diverge.
#[derive(Clone)]
struct Fragile {
    inner: SyntheticRobot,
    doomed: bool,
}

impl Robot for Fragile {
    fn info(&self) -> &RobotInfo {
        self.inner.info()
    }
    fn readings(&self) -> &RawReadings {
        self.inner.readings()
    }
    fn ground_truth(&self) -> GroundTruth {
        self.inner.ground_truth()
    }
    fn step(&mut self, cmd: &MotionCommand) -> Result<(), RobotError> {
        if self.doomed {
            return Err(RobotError::Diverged {
                t: self.inner.readings().t,
                reason: "trunk velocity 1e9 m/s".into(),
            });
        }
        self.inner.step(cmd)
    }
    fn apply(&mut self, d: &Disturbance) -> Result<(), RobotError> {
        if let Disturbance::Push(p) = d {
            self.doomed |= p.impulse > 2.0;
        }
        self.inner.apply(d)
    }
}

#[derive(Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct NoConfig {}
impl Validate for NoConfig {}

struct FragileFactory;
impl PluginFactory for FragileFactory {
    const NAME: &'static str = "fragile_test_robot";
    const DESCRIPTION: &'static str = "test: diverges after a push above 2 N·s";
    type Config = NoConfig;
    type Output = Box<dyn Robot>;
    fn build(_: NoConfig, ctx: &BuildContext<'_>) -> Result<Self::Output, ConfigError> {
        Ok(Box::new(Fragile {
            inner: SyntheticRobot::new(SyntheticConfig::default(), ctx.control_dt),
            doomed: false,
        }))
    }
}
inventory::submit!(PluginRegistration::of::<FragileFactory>());

#[test]
fn diverged_trials_are_invalid_and_not_counted() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("fragile.ron");
    std::fs::write(
        &path,
        r#"Scenario(
    name: "fragile",
    robot: (type: "fragile_test_robot"),
    indicators: [(id: "tilt", type: "tilt_threshold")],
    duration: 10.0,
    experiment: (
        kind: Falls,
        speeds: [(0.5, 0.0, 0.0)],
        pushes: (points: ["trunk_front"], impulses: List([0.5, 1.0, 3.0, 4.0]), phases: [Double, SingleLeft]),
        repetitions: 2,
        warmup: 2.0,
        trial_duration: 3.0,
    ),
)"#,
    )
    .expect("write");
    let s = Scenario::from_file(&path).expect("scenario");
    let o = run_experiment(
        &s,
        &ExperimentOptions {
            out_dir: Some(dir.path().join("out")),
            threads: Some(1),
            ..ExperimentOptions::default()
        },
    )
    .expect("experiment");
    assert_eq!(o.summary["trials"], 16);
    assert_eq!(o.summary["invalid_trials"], 8);
    assert_eq!(o.summary["valid_trials"], 8);
    let reasons = o.summary["invalid_reasons"].as_object().expect("reasons");
    assert!(
        reasons
            .keys()
            .any(|r| r.contains("diverged") && r.contains("1e9")),
        "{reasons:?}"
    );
    for r in &o.results {
        if r.impulse_ns > 2.0 {
            assert!(
                !r.valid && !r.fell,
                "an invalid trial is neither a fall nor a non-fall"
            );
        }
    }
    let levels = o.summary["per_condition"]["scenario"]["levels"]
        .as_array()
        .expect("levels");
    for l in levels {
        let impulse = l["impulse_ns"].as_f64().expect("impulse");
        if impulse > 2.0 {
            assert_eq!(
                l["trials"], 0,
                "invalid trials are not counted at {impulse} N·s"
            );
            assert!(l["fall_probability"].is_null());
        } else {
            assert_eq!(l["trials"], 4);
        }
    }
    let csv = std::fs::read_to_string(dir.path().join("out/trials.csv")).expect("csv");
    assert_eq!(
        csv.lines()
            .filter(|l| l.contains(",false,simulation diverged"))
            .count(),
        8
    );
}

#[test]
fn a_huge_push_on_jupp_ends_the_run_without_a_panic() {
    let huge = |impulse: &str| {
        Scenario::from_str_at(
            &format!(
                r#"Scenario(
    name: "huge",
    robot: (type: "jupp"),
    command: [(t: 0.0, target: (0.0, 0.0, 0.0)), (t: 1.0, target: (0.5, 0.0, 0.0))],
    disturbances: [Push(at: 1.5, point: "trunk_front", impulse: {impulse}, duration: 0.001)],
    duration: 3.0,
)"#
            ),
            Path::new("huge.ron"),
        )
    };
    // Beyond the scenario's bound (MAX_IMPULSE_NS) a push is refused with its field.
    let e = huge("1e7").expect_err("a 10 MN·s push is refused");
    assert!(e.to_string().contains("disturbances[0].impulse"), "{e}");
    // The largest allowed push, 100 N·s in 1 ms, diverges or fells the robot.
    let s = huge("100.0").expect("scenario");
    let mut run = Run::from_scenario(&s, upright::registry().expect("registry")).expect("run");
    let summary = run.run_to_end();
    match run.end() {
        RunEnd::Invalid => {
            let reason = summary.invalid_reason.expect("reason");
            assert!(reason.contains("diverged"), "{reason}");
            assert!(!summary.valid);
        }
        RunEnd::Fell => assert!(summary.valid, "a fall is a valid outcome"),
        other => panic!("a 100 N·s push neither diverged nor felled the robot: {other:?}"),
    }
}

/// The synthetic double, falling after 0.5 s (or, with `diverge`, diverging after 1 s) of its
/// warm-up.
#[derive(Clone)]
struct ShortLived {
    inner: SyntheticRobot,
    diverge: bool,
    nan_state: bool,
}

impl Robot for ShortLived {
    fn info(&self) -> &RobotInfo {
        self.inner.info()
    }
    fn readings(&self) -> &RawReadings {
        self.inner.readings()
    }
    fn ground_truth(&self) -> GroundTruth {
        let mut g = self.inner.ground_truth();
        if self.nan_state && self.inner.readings().t > 0.5 {
            g.com[0] = f64::NAN;
            return g;
        }
        if !self.diverge && self.inner.readings().t > 0.5 {
            g.fallen = true;
            g.tilt = 1.5;
        }
        g
    }
    fn step(&mut self, cmd: &MotionCommand) -> Result<(), RobotError> {
        if self.diverge && self.inner.readings().t > 1.0 {
            return Err(RobotError::Diverged {
                t: self.inner.readings().t,
                reason: "gave out while walking undisturbed".into(),
            });
        }
        self.inner.step(cmd)
    }
    fn apply(&mut self, d: &Disturbance) -> Result<(), RobotError> {
        self.inner.apply(d)
    }
}

#[derive(Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ShortLivedConfig {
    diverge: bool,
    #[serde(default)]
    nan_state: bool,
}
impl Validate for ShortLivedConfig {}

struct ShortLivedFactory;
impl PluginFactory for ShortLivedFactory {
    const NAME: &'static str = "short_lived_test_robot";
    const DESCRIPTION: &'static str = "test: falls (or diverges) after 1 s";
    type Config = ShortLivedConfig;
    type Output = Box<dyn Robot>;
    fn build(c: ShortLivedConfig, ctx: &BuildContext<'_>) -> Result<Self::Output, ConfigError> {
        Ok(Box::new(ShortLived {
            inner: SyntheticRobot::new(SyntheticConfig::default(), ctx.control_dt),
            diverge: c.diverge,
            nan_state: c.nan_state,
        }))
    }
}
inventory::submit!(PluginRegistration::of::<ShortLivedFactory>());

#[test]
fn trials_of_a_warm_up_that_ended_are_invalid_not_zero_length_non_falls() {
    for (diverge, says) in [(false, "fell during the warm-up"), (true, "gave out")] {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("short.ron");
        std::fs::write(
            &path,
            format!(
                r#"Scenario(
    name: "short",
    robot: (type: "short_lived_test_robot", config: (diverge: {diverge})),
    indicators: [(id: "tilt", type: "tilt_threshold")],
    duration: 10.0,
    experiment: (
        kind: Falls,
        speeds: [(0.5, 0.0, 0.0)],
        pushes: (points: ["trunk_front"], impulses: List([0.5, 1.0]), phases: [Double]),
        repetitions: 2,
        warmup: 2.0,
        trial_duration: 3.0,
    ),
)"#
            ),
        )
        .expect("write");
        let s = Scenario::from_file(&path).expect("scenario");
        let o = run_experiment(
            &s,
            &ExperimentOptions {
                out_dir: Some(dir.path().join("out")),
                threads: Some(1),
                ..ExperimentOptions::default()
            },
        )
        .expect("experiment");
        assert_eq!(o.summary["trials"], 4);
        assert_eq!(o.summary["valid_trials"], 0, "diverge {diverge}");
        for r in &o.results {
            assert!(!r.valid, "{r:?}");
            let reason = r.invalid_reason.as_deref().unwrap_or_default();
            assert!(
                reason.contains("warm-up") && reason.contains(says),
                "{reason}"
            );
        }
    }
}

#[test]
fn a_state_that_turns_non_finite_makes_the_run_invalid_never_a_valid_non_fall() {
    let s = Scenario::from_str_at(
        r#"Scenario(
    name: "nan",
    robot: (type: "short_lived_test_robot", config: (diverge: false, nan_state: true)),
    indicators: [(id: "tilt", type: "tilt_threshold")],
    duration: 2.0,
)"#,
        Path::new("nan.ron"),
    )
    .expect("scenario");
    let mut run = Run::from_scenario(&s, upright::registry().expect("registry")).expect("run");
    let summary = run.run_to_end();
    assert_eq!(run.end(), &RunEnd::Invalid);
    assert!(!summary.valid);
    let reason = summary.invalid_reason.expect("reason");
    assert!(
        reason.contains("non-finite") && reason.contains("t = 0.5"),
        "{reason}"
    );
}
