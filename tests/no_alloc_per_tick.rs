//! The per-tick path of `zmp` and `capture_point` does not allocate (with a robot
//! whose kinematics does not allocate), nor that of `attitude_fusion`,
//! `tilt_threshold`, `slow_down` and `stop_walk` (`attitude`: see
//! `attitude_no_alloc.rs`), nor the whole pipeline's tick. Counted with a global allocator that counts
//! the allocations of the current thread only, so parallel tests do not interfere.

use std::path::Path;

use upright_core::{
    AttitudeEstimate, InitContext, InstabilityIndicator, MotionCommand, Observation, Pipeline,
    Reflex, Robot, Sensor, SignalLayout,
};
use upright_plugins::attitude_fusion::{AttitudeFusionConfig, AttitudeFusionSensor};
use upright_plugins::capture_point::{CapturePointConfig, CapturePointIndicator};
use upright_plugins::slow_down::{SlowDown, SlowDownConfig};
use upright_plugins::stop_walk::{StopWalk, StopWalkConfig};
use upright_plugins::tilt_threshold::{TiltThreshold, TiltThresholdConfig};
use upright_plugins::zmp::{ZmpConfig, ZmpIndicator};
use upright_test_support::lipm_double::{LipmDouble, LipmParams};
use upright_test_support::{CountingAllocator, allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn indicators_do_not_allocate_per_tick() {
    let dt = 0.012;
    let mut robot = LipmDouble::new(LipmParams::default());
    let info = robot.info().clone();
    let layout = SignalLayout::default();
    let ids = vec!["x".to_string()];
    let ctx = InitContext {
        plugin_id: "x",
        robot: &info,
        control_dt: dt,
        layout: &layout,
        indicator_ids: &ids,
        base_dir: Path::new("."),
    };
    let mut zmp = ZmpIndicator::new(ZmpConfig::default());
    let mut cp = CapturePointIndicator::new(CapturePointConfig::default());
    zmp.init(&ctx).expect("zmp");
    cp.init(&ctx).expect("cp");
    let mut out_z = vec![0.0; zmp.signal_names().len()];
    let mut out_c = vec![0.0; cp.signal_names().len()];
    // Readings recorded beforehand: the robot double itself allocates its readings.
    let mut ticks = Vec::new();
    for _ in 0..300 {
        let truth = robot.ground_truth();
        ticks.push((robot.readings().clone(), truth));
        robot
            .step(&MotionCommand::walk([0.6, 0.0, 0.2]))
            .expect("step");
    }
    let mut obs = Observation {
        dt,
        ..Observation::default()
    };
    obs.raw = ticks[0].0.clone();
    // The counter sees this thread's allocations.
    let b = allocations();
    let probe = std::hint::black_box(vec![1u8; 16]);
    assert!(allocations() > b);
    drop(probe);
    let mut during = 0;
    for (raw, truth) in &ticks {
        obs.raw.clone_from(raw); // same sizes: reuses the buffers
        obs.attitude = Some(AttitudeEstimate {
            roll: truth.roll,
            pitch: truth.pitch,
            ..AttitudeEstimate::default()
        });
        let before = allocations();
        let tz = zmp.update(&obs, &mut out_z);
        let tc = cp.update(&obs, &mut out_c);
        during += allocations() - before;
        assert!(tz.is_finite() && tc.is_finite());
    }
    assert!(cp.estimate().valid);
    assert_eq!(during, 0, "allocations in 300 ticks of zmp + capture_point");

    // The sensor, the threshold baseline and both reflexes (driven by indicator "x").
    let mut fusion = AttitudeFusionSensor::new(AttitudeFusionConfig::default(), dt);
    let mut tilt = TiltThreshold::new(TiltThresholdConfig::default());
    let mut slow = SlowDown::new(SlowDownConfig {
        indicator: "x".into(),
        ..SlowDownConfig::default()
    });
    let mut stop = StopWalk::new(StopWalkConfig {
        indicator: "x".into(),
        ..StopWalkConfig::default()
    });
    fusion.init(&ctx).expect("fusion");
    tilt.init(&ctx).expect("tilt");
    slow.init(&ctx).expect("slow");
    stop.init(&ctx).expect("stop");
    let mut out_f = vec![0.0; fusion.signal_names().len()];
    let mut out_t = vec![0.0; tilt.signal_names().len()];
    let mut out_s = vec![0.0; slow.signal_names().len()];
    let mut out_w = vec![0.0; stop.signal_names().len()];
    obs.tau = vec![0.0];
    let mut during = 0;
    for (k, (raw, _)) in ticks.iter().enumerate() {
        obs.raw.clone_from(raw);
        // A τ that rises and falls so that both reflexes go through their phases.
        obs.tau[0] = if (100..160).contains(&k) { 0.95 } else { 0.1 };
        let before = allocations();
        fusion.update(&mut obs, &mut out_f);
        let tt = tilt.update(&obs, &mut out_t);
        let a = slow.update(&obs, &mut out_s);
        let b = stop.update(&obs, &mut out_w);
        during += allocations() - before;
        assert!(tt.is_finite() && a.activation.is_finite() && b.activation.is_finite());
    }
    assert_eq!(
        during, 0,
        "allocations in 300 ticks of attitude_fusion + tilt_threshold + slow_down + stop_walk"
    );
}

/// The whole pipeline's tick (copy of the readings, the shared forward kinematics,
/// every stage, the combination of the reflexes) does not allocate either.
#[test]
fn pipeline_tick_does_not_allocate() {
    let robot = LipmDouble::new(LipmParams::default());
    assert_eq!(
        pipeline_allocations(Box::new(robot)),
        0,
        "allocations in 299 pipeline ticks"
    );
}

/// On Jupp too, whose kinematics the pipeline evaluates with the run's own body pass
/// (`JuppBodyPass`, which keeps its last pass), with the ground support shared
/// between the ZMP and capture-point indicators through `Observation::shared`.
#[test]
fn pipeline_tick_on_jupp_does_not_allocate() {
    let robot = upright_robots::JuppRobot::default_robot(upright_robots::JuppOptions {
        seed: 5,
        ..upright_robots::JuppOptions::default()
    })
    .expect("robot");
    assert_eq!(
        pipeline_allocations(Box::new(robot)),
        0,
        "allocations in 299 pipeline ticks"
    );
}

/// Allocations in 299 ticks of a pipeline (fusion; ZMP, capture point, tilt; slow
/// down, stop walk) on 300 readings of `robot` walking, after a first tick that sizes
/// every buffer.
fn pipeline_allocations(mut robot: Box<dyn Robot>) -> usize {
    let dt = 0.012; // the control period of both robots here
    let info = robot.info().clone();
    let mut ticks = Vec::new();
    for _ in 0..300 {
        ticks.push(robot.readings().clone());
        robot
            .step(&MotionCommand::walk([0.6, 0.0, 0.2]))
            .expect("step");
    }
    let sensors: Vec<(String, Box<dyn Sensor>)> = vec![(
        "fusion".into(),
        Box::new(AttitudeFusionSensor::new(
            AttitudeFusionConfig::default(),
            dt,
        )),
    )];
    let indicators: Vec<(String, Box<dyn InstabilityIndicator>)> = vec![
        (
            "x".into(),
            Box::new(ZmpIndicator::new(ZmpConfig::default())),
        ),
        (
            "cp".into(),
            Box::new(CapturePointIndicator::new(CapturePointConfig::default())),
        ),
        (
            "tilt".into(),
            Box::new(TiltThreshold::new(TiltThresholdConfig::default())),
        ),
    ];
    let reflexes: Vec<(String, Box<dyn Reflex>)> = vec![
        (
            "slow".into(),
            Box::new(SlowDown::new(SlowDownConfig {
                indicator: "x".into(),
                ..SlowDownConfig::default()
            })),
        ),
        (
            "stop".into(),
            Box::new(StopWalk::new(StopWalkConfig {
                indicator: "x".into(),
                ..StopWalkConfig::default()
            })),
        ),
    ];
    let mut pipeline =
        Pipeline::new(&info, dt, Path::new("."), sensors, indicators, reflexes).expect("pipeline");
    // First tick sizes every buffer.
    pipeline.tick(0, &ticks[0], [0.6, 0.0, 0.2]);
    assert!(
        pipeline.observation().body.is_some(),
        "zmp asks for the shared kinematics"
    );
    let mut during = 0;
    for (k, raw) in ticks.iter().enumerate().skip(1) {
        let before = allocations();
        let cmd = pipeline.tick(k as u64, raw, [0.6, 0.0, 0.2]);
        during += allocations() - before;
        assert!(cmd.speed_scale.is_finite());
    }
    assert!(pipeline.tau().iter().all(|t| t.is_finite()));
    during
}
