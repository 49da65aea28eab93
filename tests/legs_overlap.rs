//! With `judge.legs_overlap_m`, legs that pass into each other after a push count as
//! a fall (the simulation has no leg-to-leg contact, and a real robot would trip over
//! its own legs); a few millimetres, an overlap before any push, or no such judge
//! setting, do not.

use std::path::Path;

use serde::{Deserialize, Serialize};
use upright_core::config::{ConfigError, Validate};
use upright_core::synthetic_robot::{SyntheticConfig, SyntheticRobot};
use upright_core::{
    BuildContext, Disturbance, GroundTruth, MotionCommand, PluginFactory, PluginRegistration,
    RawReadings, Robot, RobotError, RobotInfo, Run, RunEnd, Scenario,
};

/// The synthetic double whose legs report an overlap of `depth` m (legs_distance
/// = −depth) before (`before`) or after the first push.
#[derive(Clone)]
struct Crossing {
    inner: SyntheticRobot,
    depth: f64,
    before: bool,
    pushed: bool,
}

impl Robot for Crossing {
    fn info(&self) -> &RobotInfo {
        self.inner.info()
    }
    fn readings(&self) -> &RawReadings {
        self.inner.readings()
    }
    fn ground_truth(&self) -> GroundTruth {
        let overlapping = self.pushed != self.before;
        GroundTruth {
            legs_distance: if overlapping { -self.depth } else { 0.02 },
            ..self.inner.ground_truth()
        }
    }
    fn step(&mut self, cmd: &MotionCommand) -> Result<(), RobotError> {
        self.inner.step(cmd)
    }
    fn apply(&mut self, d: &Disturbance) -> Result<(), RobotError> {
        self.pushed = true;
        self.inner.apply(d)
    }
}

#[derive(Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct CrossingConfig {
    depth: f64,
    before: bool,
}
impl Validate for CrossingConfig {}

struct CrossingFactory;
impl PluginFactory for CrossingFactory {
    const NAME: &'static str = "crossing_legs_test_robot";
    const DESCRIPTION: &'static str = "test: reports overlapping legs before or after a push";
    type Config = CrossingConfig;
    type Output = Box<dyn Robot>;
    fn build(c: CrossingConfig, ctx: &BuildContext<'_>) -> Result<Self::Output, ConfigError> {
        Ok(Box::new(Crossing {
            inner: SyntheticRobot::new(SyntheticConfig::default(), ctx.control_dt),
            depth: c.depth,
            before: c.before,
            pushed: false,
        }))
    }
}
inventory::submit!(PluginRegistration::of::<CrossingFactory>());

fn run(depth: f64, before: bool, judged: bool) -> (RunEnd, Option<f64>) {
    let judge = if judged { "Some(0.01)" } else { "None" };
    let s = Scenario::from_str_at(
        &format!(
            r#"Scenario(
    name: "crossing",
    robot: (type: "crossing_legs_test_robot", config: (depth: {depth}, before: {before})),
    command: [(t: 0.0, target: (0.3, 0.0, 0.0))],
    disturbances: [Push(at: 2.0, point: "trunk_front", impulse: 0.05)],
    duration: 5.0,
    judge: (legs_overlap_m: {judge}),
)"#
        ),
        Path::new("crossing.ron"),
    )
    .expect("scenario");
    let mut run = Run::from_scenario(&s, upright::registry().expect("registry")).expect("run");
    let summary = run.run_to_end();
    (run.end().clone(), summary.fall_time_s)
}

#[test]
fn legs_overlapping_after_a_push_are_a_fall() {
    let (end, fall) = run(0.02, false, true);
    assert_eq!(end, RunEnd::Fell);
    let t = fall.expect("a fall time");
    assert!(
        (2.0..2.05).contains(&t),
        "the fall is when the legs overlap: {t}"
    );
}

#[test]
fn brushing_legs_overlaps_before_any_push_and_unjudged_runs_are_not() {
    for (depth, before, judged) in [
        (0.003, false, true),
        (0.02, true, true),
        (0.02, false, false),
    ] {
        let (end, fall) = run(depth, before, judged);
        assert_eq!(
            fall, None,
            "depth {depth}, before the push {before}, judged {judged}"
        );
        assert_ne!(end, RunEnd::Fell);
    }
}
