//! End to end on the physics-free `synthetic` robot double: fusion → learning → model
//! file → `attitude` indicator in a pipeline; false alarms while walking, detection
//! after a push that tips the robot; and property tests that τ stays in [0, 1].

use std::path::Path;
use std::sync::Arc;

use proptest::prelude::*;
use upright_core::synthetic_robot::{SyntheticConfig, SyntheticRobot};
use upright_core::{
    AttitudeEstimate, BuildContext, Disturbance, GaitReading, InstabilityIndicator, MotionCommand,
    Pipeline, PluginFactory, Push, RawReadings, Robot, Sensor,
};

use crate::attitude_fusion::{AttitudeFusion, AttitudeFusionConfig, AttitudeFusionSensor};
use crate::attitude_indicator::{AttitudeIndicatorConfig, AttitudeIndicatorFactory};
use crate::attitude_learner::{AttitudeLearner, LearnerConfig, SteadyLimits};
use crate::attitude_model::AttitudeModel;
use crate::speed_grid::SpeedGrid;

const DT: f64 = 0.012;

/// Deterministic noise in [-1, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// The double's readings with a gyro bias and white noise added (it has none itself).
fn noisy(raw: &RawReadings, rng: &mut Lcg) -> RawReadings {
    let mut r = raw.clone();
    r.imu.gyro_roll += 0.02 + 0.03 * rng.next();
    r.imu.gyro_pitch += -0.015 + 0.03 * rng.next();
    r.imu.accel_x += 0.15 * rng.next();
    r.imu.accel_y += 0.15 * rng.next();
    if let Some(z) = &mut r.imu.accel_z {
        *z += 0.15 * rng.next();
    }
    r
}

fn grid() -> SpeedGrid {
    SpeedGrid {
        v_x: vec![0.0, 0.25, 0.5],
        v_y: vec![-0.25, 0.0, 0.25],
        v_theta: vec![0.0],
    }
}

/// Learns on the double walking a test sequence: forward speed ramped 0.05 → 0.5 → 0.05,
/// then sideways, then both (continuous changes), 300 s in all.
fn learn() -> (AttitudeModel, crate::attitude_learner::LearnReport) {
    let mut robot = SyntheticRobot::new(SyntheticConfig::default(), DT);
    let cfg = LearnerConfig {
        grid: grid(),
        min_weight: 20.0,
        seed: Some(1),
        // This sequence never holds a speed: learn every clean period, the paper's way.
        steady: SteadyLimits {
            periods: 0,
            tolerance: 0.0,
        },
        ..LearnerConfig::default()
    };
    let mut learner = AttitudeLearner::new(&robot.info().model_key, cfg, DT).expect("learner");
    let mut fusion = AttitudeFusion::new(AttitudeFusionConfig::default(), DT);
    let mut rng = Lcg(1);
    let n = (300.0 / DT) as usize;
    for i in 0..n {
        let t = i as f64 * DT;
        let tri = |t: f64, period: f64| {
            let x = (t / period).fract();
            1.0 - (2.0 * x - 1.0).abs()
        };
        let target = if t < 100.0 {
            [0.05 + 0.45 * tri(t, 50.0), 0.0, 0.0]
        } else if t < 200.0 {
            [0.0, 0.3 * (std::f64::consts::TAU * t / 50.0).sin(), 0.0]
        } else {
            [
                0.05 + 0.45 * tri(t, 40.0),
                0.3 * (std::f64::consts::TAU * t / 33.0).sin(),
                0.0,
            ]
        };
        let raw = noisy(robot.readings(), &mut rng);
        let (est, _) = fusion.update(&raw.imu, DT);
        learner.observe(&raw, &est);
        robot.step(&MotionCommand::walk(target)).expect("step");
    }
    (learner.finish().expect("model"), learner.report())
}

fn pipeline(robot: &SyntheticRobot, base_dir: &Path, model_file: &str) -> Pipeline {
    let ctx = BuildContext {
        seed: 0,
        control_dt: DT,
        physics_dt: 0.001,
        base_dir,
    };
    let cfg = AttitudeIndicatorConfig {
        model: Some(model_file.into()),
        ..AttitudeIndicatorConfig::default()
    };
    let indicator: Box<dyn InstabilityIndicator> =
        AttitudeIndicatorFactory::build(cfg, &ctx).expect("build");
    let sensor: Box<dyn Sensor> = Box::new(AttitudeFusionSensor::new(
        AttitudeFusionConfig::default(),
        DT,
    ));
    Pipeline::new(
        robot.info(),
        DT,
        base_dir,
        vec![("fusion".into(), sensor)],
        vec![("attitude".into(), indicator)],
        vec![],
    )
    .expect("pipeline")
}

#[test]
fn learned_model_detects_a_tipping_push_with_few_false_alarms() {
    let (model, report) = learn();
    eprintln!(
        "learned: {} periods used of {}, {} mirrored; weights {:?}",
        report.periods_used,
        report.periods_seen,
        report.mirrored_periods,
        report
            .models
            .iter()
            .map(|m| m.weight.round())
            .collect::<Vec<_>>()
    );
    assert!(report.periods_used > 400, "{}", report.periods_used);
    let dir = tempfile::tempdir().expect("tempdir");
    model
        .save_atomic(&dir.path().join("synthetic_model.ron"))
        .expect("save");
    let bytes = std::fs::metadata(dir.path().join("synthetic_model.ron"))
        .expect("meta")
        .len();
    eprintln!(
        "model file: {bytes} bytes for {} support models",
        model.models.len()
    );

    // Cost of one detection tick (test build, opt-level 1): model evaluation, symmetry
    // decision once per period, model interpolation once per period.
    {
        let m = Arc::new(model.clone());
        let cfg = AttitudeIndicatorConfig::default();
        let mut d = crate::attitude_detector::AttitudeDetector::new(m, cfg.detector_params(DT), DT);
        let n = 200_000;
        let start = std::time::Instant::now();
        let mut acc = 0.0;
        for i in 0..n {
            let phase = -std::f64::consts::PI + (i % 48) as f64 * std::f64::consts::TAU / 48.0;
            let g = GaitReading {
                phase,
                speed: [0.3, 0.1, 0.0],
                walking: true,
                period: (i / 48) as u64,
            };
            let a = AttitudeEstimate {
                roll: 0.01 * phase.sin(),
                ..AttitudeEstimate::default()
            };
            acc += d.step(&g, Some(&a)).tau;
        }
        let per_tick = start.elapsed().as_secs_f64() / n as f64;
        eprintln!(
            "detector: {:.2} µs per tick (checksum {acc:.3})",
            per_tick * 1e6
        );
        assert!(per_tick < 50e-6, "{per_tick}");
    }

    // Undisturbed walking at a support speed and between support speeds.
    for speed in [[0.25, 0.0, 0.0], [0.4, 0.1, 0.0], [0.1, -0.2, 0.0]] {
        let mut robot = SyntheticRobot::new(SyntheticConfig::default(), DT);
        let mut p = pipeline(&robot, dir.path(), "synthetic_model.ron");
        let mut rng = Lcg(77);
        let (mut alarms, mut counted) = (0, 0);
        let mut tau_sum = 0.0;
        for tick in 0..(150.0 / DT) as u64 {
            let raw = noisy(robot.readings(), &mut rng);
            let cmd = p.tick(tick, &raw, speed);
            robot.step(&cmd).expect("step");
            // Count after 30 s: the fusion's bias calibration starts from 0 here.
            if tick as f64 * DT > 30.0 {
                counted += 1;
                tau_sum += p.tau()[0];
                if p.tau()[0] > 0.5 {
                    alarms += 1;
                }
            }
        }
        let rate = alarms as f64 / counted as f64;
        eprintln!(
            "speed {speed:?}: false alarm rate {:.3} % over {:.0} s, mean τ {:.3}",
            100.0 * rate,
            counted as f64 * DT,
            tau_sum / counted as f64
        );
        assert!(rate < 0.005, "false alarm rate {rate} at {speed:?}");
    }

    // A push from the left that tips the robot.
    let mut robot = SyntheticRobot::new(SyntheticConfig::default(), DT);
    let mut p = pipeline(&robot, dir.path(), "synthetic_model.ron");
    let mut rng = Lcg(5);
    let push_at = 40.0;
    let (mut pushed, mut detect, mut tilt25) = (None, None, None);
    let mut tau_before: f64 = 0.0;
    for tick in 0..(50.0 / DT) as u64 {
        let t = tick as f64 * DT;
        let raw = noisy(robot.readings(), &mut rng);
        let cmd = p.tick(tick, &raw, [0.25, 0.0, 0.0]);
        let truth = robot.ground_truth();
        if pushed.is_none() && t >= push_at {
            robot
                .apply(&Disturbance::Push(Push {
                    point: "trunk_left".into(),
                    impulse: 2.5,
                    duration: 0.01,
                }))
                .expect("push");
            pushed = Some(t);
        }
        if pushed.is_none() && t > push_at - 5.0 {
            tau_before = tau_before.max(p.tau()[0]);
        }
        if pushed.is_some() && detect.is_none() && p.tau()[0] > 0.5 {
            detect = Some(t);
        }
        if pushed.is_some() && tilt25.is_none() && truth.tilt > 25f64.to_radians() {
            tilt25 = Some(t);
        }
        robot.step(&cmd).expect("step");
    }
    let (t0, td, t25) = (
        pushed.expect("pushed"),
        detect.expect("detected"),
        tilt25.expect("the push tipped the robot past 25°"),
    );
    eprintln!(
        "push at {t0:.3} s: τ > 0.5 after {:.0} ms, 25° tilt after {:.0} ms (forewarn {:.0} ms); max τ in the 5 s before: {tau_before:.3}",
        1000.0 * (td - t0),
        1000.0 * (t25 - t0),
        1000.0 * (t25 - td)
    );
    assert!(tau_before < 0.5, "{tau_before}");
    assert!(
        td - t0 <= 0.1 + 1e-9,
        "detected {} s after the push",
        td - t0
    );
    assert!(td < t25);
}

#[test]
fn a_model_for_another_robot_is_refused_at_init() {
    let robot = SyntheticRobot::new(SyntheticConfig::default(), DT);
    let mut model = crate::attitude_model::tests::affine_model(SpeedGrid::default());
    model.model_key = "jupp-v2".into();
    let dir = tempfile::tempdir().expect("tempdir");
    model
        .save_atomic(&dir.path().join("jupp.ron"))
        .expect("save");
    let ctx = BuildContext {
        seed: 0,
        control_dt: DT,
        physics_dt: 0.001,
        base_dir: dir.path(),
    };
    let cfg = AttitudeIndicatorConfig {
        model: Some("jupp.ron".into()),
        ..AttitudeIndicatorConfig::default()
    };
    let ind = AttitudeIndicatorFactory::build(cfg, &ctx).expect("file loads");
    let e = Pipeline::new(
        robot.info(),
        DT,
        dir.path(),
        vec![],
        vec![("att".into(), ind)],
        vec![],
    )
    .err()
    .expect("refused");
    let msg = e.to_string();
    assert!(
        msg.contains("`jupp-v2`") && msg.contains("`synthetic-v1`"),
        "{msg}"
    );
    // No model configured and none ships for the double: a clear error.
    let ind =
        AttitudeIndicatorFactory::build(AttitudeIndicatorConfig::default(), &ctx).expect("build");
    let e = Pipeline::new(
        robot.info(),
        DT,
        dir.path(),
        vec![],
        vec![("att".into(), ind)],
        vec![],
    )
    .err()
    .expect("no default model");
    assert!(
        e.to_string().contains("synthetic-v1") && e.to_string().contains("upright learn"),
        "{e}"
    );
    // A missing file is a build error naming the path.
    let cfg = AttitudeIndicatorConfig {
        model: Some("missing.ron".into()),
        ..AttitudeIndicatorConfig::default()
    };
    let e = AttitudeIndicatorFactory::build(cfg, &ctx)
        .err()
        .expect("missing");
    assert!(e.to_string().contains("missing.ron"), "{e}");
}

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -1.0..1.0f64,
        1 => prop::num::f64::ANY,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Whatever the attitude, gait phase, speed and flags, τ stays finite in [0, 1].
    #[test]
    fn tau_stays_in_unit_interval_for_arbitrary_input(
        stream in prop::collection::vec(
            (any_f64(), any_f64(), any_f64(), any_f64(), any_f64(), any_f64(), any::<bool>(), 0u64..4, any::<bool>()),
            1..400,
        )
    ) {
        let model = Arc::new(crate::attitude_model::tests::affine_model(SpeedGrid::default()));
        let cfg = AttitudeIndicatorConfig::default();
        let mut d = crate::attitude_detector::AttitudeDetector::new(model, cfg.detector_params(DT), DT);
        let mut period = 0u64;
        for (r, rr, p, pr, phase, v, walking, dp, has) in stream {
            period = period.wrapping_add(dp);
            let g = GaitReading { phase: phase * 4.0, speed: [v, -v, v * 3.0], walking, period };
            let a = AttitudeEstimate { roll: r, roll_rate: rr * 10.0, pitch: p, pitch_rate: pr * 10.0 };
            let o = d.step(&g, has.then_some(&a));
            prop_assert!(o.tau.is_finite() && (0.0..=1.0).contains(&o.tau), "τ = {}", o.tau);
        }
    }

    /// The same through the fusion sensor: arbitrary raw IMU streams give a finite
    /// attitude and a τ in [0, 1].
    #[test]
    fn fusion_and_indicator_stay_finite_for_arbitrary_imu(
        stream in prop::collection::vec(
            (any_f64(), any_f64(), any_f64(), any_f64(), any_f64(), any::<bool>()),
            1..300,
        )
    ) {
        let model = Arc::new(crate::attitude_model::tests::affine_model(SpeedGrid::default()));
        let cfg = AttitudeIndicatorConfig::default();
        let mut d = crate::attitude_detector::AttitudeDetector::new(model, cfg.detector_params(DT), DT);
        let mut f = AttitudeFusion::new(AttitudeFusionConfig::default(), DT);
        for (i, (ax, ay, az, gr, gp, dual)) in stream.into_iter().enumerate() {
            let imu = upright_core::ImuReading {
                accel_x: ax * 20.0,
                accel_y: ay * 20.0,
                accel_z: if dual { None } else { Some(9.81 + az * 20.0) },
                gyro_roll: gr * 6.0,
                gyro_pitch: gp * 6.0,
                gyro_yaw: None,
            };
            let (e, _) = f.update(&imu, DT);
            prop_assert!(e.as_array().iter().all(|x| x.is_finite()), "{e:?}");
            let phase = -std::f64::consts::PI + (i % 48) as f64 * std::f64::consts::TAU / 48.0;
            let g = GaitReading { phase, speed: [0.2, 0.0, 0.0], walking: true, period: (i / 48) as u64 };
            let o = d.step(&g, Some(&e));
            prop_assert!(o.tau.is_finite() && (0.0..=1.0).contains(&o.tau), "τ = {}", o.tau);
        }
    }
}
