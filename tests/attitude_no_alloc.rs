//! The per-tick paths of `attitude_fusion`, `attitude` and the learner do not allocate,
//! also across gait-period boundaries (model interpolation, symmetric-case decision,
//! period resampling). Counted with a global allocator that counts the allocations of
//! the current thread only, so parallel tests do not interfere.

use std::path::Path;
use std::sync::Arc;

use upright_core::synthetic_robot::{SyntheticConfig, SyntheticRobot};
use upright_core::{
    InitContext, InstabilityIndicator, MotionCommand, Observation, Robot, Sensor, SignalLayout,
};
use upright_plugins::attitude_learner::{AttitudeLearner, LearnerConfig};
use upright_plugins::speed_grid::SpeedGrid;
use upright_plugins::{
    AttitudeFusionConfig, AttitudeFusionSensor, AttitudeIndicator, AttitudeIndicatorConfig,
};
use upright_test_support::{CountingAllocator, allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn fusion_indicator_and_learner_do_not_allocate_per_tick() {
    let dt = 0.012;
    let mut robot = SyntheticRobot::new(SyntheticConfig::default(), dt);
    let info = robot.info().clone();
    let layout = SignalLayout::default();
    let ids = vec!["att".to_string()];
    let ctx = InitContext {
        plugin_id: "att",
        robot: &info,
        control_dt: dt,
        layout: &layout,
        indicator_ids: &ids,
        base_dir: Path::new("."),
    };
    let mut fusion = AttitudeFusionSensor::new(AttitudeFusionConfig::default(), dt);
    fusion.init(&ctx).expect("init");
    let grid = SpeedGrid {
        v_x: vec![0.0, 0.25, 0.5],
        v_y: vec![-0.25, 0.0, 0.25],
        v_theta: vec![-1.0, 0.0, 1.0],
    };
    let mut learner = AttitudeLearner::new(
        &info.model_key,
        LearnerConfig {
            grid,
            ..LearnerConfig::default()
        },
        dt,
    )
    .expect("learner");
    let mut obs = Observation {
        dt,
        ..Observation::default()
    };
    let mut out = vec![0.0; fusion.signal_names().len()];
    let step = |robot: &mut SyntheticRobot,
                fusion: &mut AttitudeFusionSensor,
                obs: &mut Observation,
                out: &mut [f64],
                i: usize| {
        obs.raw.clone_from(robot.readings());
        obs.attitude = None;
        fusion.update(obs, out);
        let v = 0.1 + 0.3 * ((i / 500) % 2) as f64;
        robot
            .step(&MotionCommand::walk([v, 0.05, 0.2]))
            .expect("step");
    };
    // Learn (the first ticks may allocate nothing either, but warm up anyway).
    for i in 0..3000 {
        step(&mut robot, &mut fusion, &mut obs, &mut out, i);
        learner.observe_observation(&obs);
    }
    let before = allocations();
    for i in 3000..6000 {
        step(&mut robot, &mut fusion, &mut obs, &mut out, i);
        learner.observe_observation(&obs);
    }
    assert_eq!(
        allocations() - before,
        0,
        "fusion + learner allocated per tick"
    );
    assert!(learner.report().periods_used > 100);

    let before = allocations();
    let model = Arc::new(learner.finish().expect("model"));
    assert!(
        allocations() > before,
        "the counter counts (finish allocates)"
    );
    let mut ind = AttitudeIndicator::new(AttitudeIndicatorConfig::default(), Some(model));
    ind.init(&ctx).expect("init");
    let mut sig = vec![0.0; ind.signal_names().len()];
    for i in 0..200 {
        step(&mut robot, &mut fusion, &mut obs, &mut out, i);
        ind.update(&obs, &mut sig);
    }
    let before = allocations();
    let mut max_tau: f64 = 0.0;
    for i in 200..5000 {
        step(&mut robot, &mut fusion, &mut obs, &mut out, i);
        max_tau = max_tau.max(ind.update(&obs, &mut sig));
    }
    assert_eq!(allocations() - before, 0, "indicator allocated per tick");
    assert!(max_tau > 0.0 && max_tau <= 1.0);
}
