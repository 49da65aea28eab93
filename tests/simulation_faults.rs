//! A diverging simulation, a state that turns non-finite or a warm-up that falls ends
//! the trials concerned as invalid with the reason; invalid trials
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

/// What goes wrong with the test robot.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
enum Fault {
    /// A push of more than 2 N·s makes the simulation diverge.
    #[default]
    DivergesAfterBigPush,
    /// The robot has fallen from 0.5 s on.
    Falls,
    /// The simulation diverges after 1 s.
    Diverges,
    /// The centre of mass is NaN from 0.5 s on.
    NanState,
    /// The simulated state stops changing at 0.5 s while the gait walks on (a
    /// stalled solver).
    Frozen,
}

/// The synthetic double with a fault.
#[derive(Clone)]
struct Faulty {
    inner: SyntheticRobot,
    fault: Fault,
    doomed: bool,
    /// The state a frozen simulation keeps reporting.
    frozen: Option<GroundTruth>,
}

impl Robot for Faulty {
    fn info(&self) -> &RobotInfo {
        self.inner.info()
    }
    fn readings(&self) -> &RawReadings {
        self.inner.readings()
    }
    fn ground_truth(&self) -> GroundTruth {
        if let Some(f) = self.frozen {
            return GroundTruth {
                t: self.inner.readings().t,
                ..f
            };
        }
        let mut g = self.inner.ground_truth();
        if self.inner.readings().t > 0.5 {
            match self.fault {
                Fault::Falls => {
                    g.fallen = true;
                    g.tilt = 1.5;
                }
                Fault::NanState => g.com[0] = f64::NAN,
                _ => {}
            }
        }
        g
    }
    fn step(&mut self, cmd: &MotionCommand) -> Result<(), RobotError> {
        let t = self.inner.readings().t;
        if self.doomed {
            return Err(RobotError::Diverged {
                t,
                reason: "trunk velocity 1e9 m/s".into(),
            });
        }
        if self.fault == Fault::Diverges && t > 1.0 {
            return Err(RobotError::Diverged {
                t,
                reason: "gave out while walking undisturbed".into(),
            });
        }
        if self.fault == Fault::Frozen && t > 0.5 && self.frozen.is_none() {
            self.frozen = Some(self.inner.ground_truth());
        }
        self.inner.step(cmd)
    }
    fn apply(&mut self, d: &Disturbance) -> Result<(), RobotError> {
        if let Disturbance::Push(p) = d {
            self.doomed |= self.fault == Fault::DivergesAfterBigPush && p.impulse > 2.0;
        }
        self.inner.apply(d)
    }
}

#[derive(Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct FaultyConfig {
    fault: Fault,
}
impl Validate for FaultyConfig {}

struct FaultyFactory;
impl PluginFactory for FaultyFactory {
    const NAME: &'static str = "faulty_test_robot";
    const DESCRIPTION: &'static str = "test: the synthetic double with a fault (see `Fault`)";
    type Config = FaultyConfig;
    type Output = Box<dyn Robot>;
    fn build(c: FaultyConfig, ctx: &BuildContext<'_>) -> Result<Self::Output, ConfigError> {
        Ok(Box::new(Faulty {
            inner: SyntheticRobot::new(SyntheticConfig::default(), ctx.control_dt),
            fault: c.fault,
            doomed: false,
            frozen: None,
        }))
    }
}
inventory::submit!(PluginRegistration::of::<FaultyFactory>());

#[test]
fn diverged_trials_are_invalid_and_not_counted() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("fragile.ron");
    std::fs::write(
        &path,
        r#"Scenario(
    name: "fragile",
    robot: (type: "faulty_test_robot", config: (fault: DivergesAfterBigPush)),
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
    assert_eq!(o.summary.trials, 16);
    assert_eq!(o.summary.invalid_trials, 8);
    assert_eq!(o.summary.valid_trials, 8);
    let reasons = &o.summary.invalid_reasons;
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
    let falls = o.summary.falls.as_ref().expect("fall figures");
    for l in &falls.per_condition["scenario"].levels {
        let impulse = l.impulse_ns;
        if impulse > 2.0 {
            assert_eq!(
                l.tally.trials, 0,
                "invalid trials are not counted at {impulse} N·s"
            );
            assert!(l.tally.fall_probability.is_none());
        } else {
            assert_eq!(l.tally.trials, 4);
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

#[test]
fn trials_of_a_warm_up_that_ended_are_invalid_not_zero_length_non_falls() {
    for (fault, says) in [
        ("Falls", "fell during the warm-up"),
        ("Diverges", "gave out"),
    ] {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("short.ron");
        std::fs::write(
            &path,
            format!(
                r#"Scenario(
    name: "short",
    robot: (type: "faulty_test_robot", config: (fault: {fault})),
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
        assert_eq!(o.summary.trials, 4);
        assert_eq!(o.summary.valid_trials, 0, "{fault}");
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
    robot: (type: "faulty_test_robot", config: (fault: NanState)),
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

#[test]
fn a_simulation_that_freezes_while_walking_is_invalid() {
    let text = |fault: &str| {
        format!(
            r#"Scenario(
    name: "frozen",
    robot: (type: "faulty_test_robot", config: (fault: {fault})),
    indicators: [(id: "tilt", type: "tilt_threshold")],
    command: [(t: 0.0, target: (0.5, 0.0, 0.0))],
    duration: 3.0,
)"#
        )
    };
    let s = Scenario::from_str_at(&text("Frozen"), Path::new("frozen.ron")).expect("scenario");
    let mut run = Run::from_scenario(&s, upright::registry().expect("registry")).expect("run");
    let summary = run.run_to_end();
    assert_eq!(run.end(), &RunEnd::Invalid);
    let reason = summary.invalid_reason.expect("reason");
    assert!(
        reason.contains("froze") && reason.contains("t = 0.5"),
        "{reason}"
    );
    // The same robot without the fault walks its 3 s.
    let plain = text("Frozen").replace(
        r#"(type: "faulty_test_robot", config: (fault: Frozen))"#,
        r#"(type: "synthetic")"#,
    );
    let s = Scenario::from_str_at(&plain, Path::new("ok.ron")).expect("scenario");
    let mut run = Run::from_scenario(&s, upright::registry().expect("registry")).expect("run");
    let summary = run.run_to_end();
    assert!(summary.valid, "{:?}", summary.invalid_reason);
    assert_eq!(run.end(), &RunEnd::Duration);
}
