//! The support polygon, ZMP indicator and capture-point check end to end on the LIPM
//! robot double (exact pendulum dynamics, known ground truth), and their behaviour on
//! garbage input and on robots that lack what they need.

use std::path::Path;

use upright_core::synthetic_robot::{SyntheticConfig, SyntheticRobot};
use upright_core::{
    AttitudeEstimate, BuildContext, ConfigSource, FootForceReading, InitContext,
    InstabilityIndicator, MotionCommand, Observation, PluginKind, Push, Registry, Robot, RobotInfo,
    SignalLayout,
};
use upright_plugins::capture_point::{CapturePointConfig, CapturePointIndicator};
use upright_plugins::com_estimator::ComEstimatorConfig;
use upright_plugins::estimation_error::{
    AttitudeFeed, ErrorPlan, TruthFrame, format_summary, measure_estimation_error,
};
use upright_plugins::support_estimate::SupportConfig;
use upright_plugins::zmp::{ZmpConfig, ZmpIndicator};
use upright_test_support::lipm_double::{LipmDouble, LipmParams, lipm_truth_frame};

const DT: f64 = 0.012;

fn init(ind: &mut dyn InstabilityIndicator, info: &RobotInfo, dt: f64) -> Result<(), String> {
    let layout = SignalLayout::default();
    let ids = vec!["x".to_string()];
    let ctx = InitContext {
        plugin_id: "x",
        robot: info,
        control_dt: dt,
        layout: &layout,
        indicator_ids: &ids,
        base_dir: Path::new("."),
    };
    ind.init(&ctx).map_err(|e| e.to_string())
}

fn truth_frame(d: &LipmDouble) -> Option<TruthFrame> {
    let (p, heading) = lipm_truth_frame(d);
    Some(TruthFrame {
        trunk_position: [p.x, p.y, p.z],
        heading,
    })
}

fn plan() -> ErrorPlan {
    ErrorPlan {
        duration: 12.0,
        target: [0.8, 0.0, 0.3],
        ramp: 2.0,
        warmup: 1.0,
        pushes: vec![
            (
                5.0,
                Push {
                    point: "trunk_rear".into(),
                    impulse: 0.3,
                    duration: 0.01,
                },
            ),
            (
                8.0,
                Push {
                    point: "trunk_left".into(),
                    impulse: 0.3,
                    duration: 0.01,
                },
            ),
        ],
        after_push: 1.0,
    }
}

#[test]
fn the_plugins_refuse_robots_without_what_they_need() {
    let robot = SyntheticRobot::new(SyntheticConfig::default(), DT);
    let mut z = ZmpIndicator::new(ZmpConfig::default());
    let e = init(&mut z, robot.info(), DT).expect_err("refused");
    assert!(e.contains("foot force sensors"), "{e}");
    let mut info = LipmDouble::new(LipmParams::default()).info().clone();
    info.kinematics = None;
    let e = init(&mut z, &info, DT).expect_err("refused");
    assert!(e.contains("forward kinematics"), "{e}");
    let mut c = CapturePointIndicator::new(CapturePointConfig::default());
    let e = init(&mut c, robot.info(), DT).expect_err("refused");
    assert!(e.contains("forward kinematics"), "{e}");
    // Foot sensors are optional for the capture point.
    let mut info = LipmDouble::new(LipmParams::default()).info().clone();
    info.has_foot_forces = false;
    init(&mut c, &info, DT).expect("kinematics and soles suffice");
}

fn build_error(name: &str, config: &str) -> Option<String> {
    let reg = Registry::global()
        .expect("registry")
        .find(PluginKind::Indicator, name)
        .expect("registered");
    let ctx = BuildContext {
        seed: 0,
        control_dt: DT,
        physics_dt: 0.001,
        base_dir: Path::new("."),
    };
    (reg.build)(&ConfigSource::inline(config), &ctx)
        .err()
        .map(|e| format!("{e} / {e:?}"))
}

#[test]
fn registered_with_checked_configs() {
    for name in ["zmp", "capture_point"] {
        assert_eq!(
            build_error(name, ""),
            None,
            "{name} builds with its defaults"
        );
    }
    let e = build_error("zmp", "(threshold: 0.01, slop: 1.0)").expect("unknown field");
    assert!(e.contains("slop"), "{e}");
    let e = build_error("zmp", "(gamma: 1.0)").expect("out of range");
    assert!(e.contains("gamma") && e.contains("1.0"), "{e}");
    let e = build_error("capture_point", "(support: (ground_tolerance: -1.0))").expect("range");
    assert!(
        e.contains("support.ground_tolerance") && e.contains("-1.0"),
        "{e}"
    );
    let e = build_error("capture_point", "(estimator: (gravity: 0.0))").expect("range");
    assert!(e.contains("estimator.gravity"), "{e}");
    assert_eq!(
        build_error(
            "capture_point",
            "(height: Fixed(0.25), threshold: 0.0, estimator: (blend_time_constant: 0.2))"
        ),
        None
    );
}

/// The oracle's support polygon is geometric (sole parts within 1 cm of the ground,
/// loaded or not), so the like-for-like comparison of the dynamic stability uses the
/// geometric contact test.
fn geometric() -> CapturePointConfig {
    CapturePointConfig {
        support: SupportConfig {
            use_foot_sensors: false,
            ..SupportConfig::default()
        },
        ..CapturePointConfig::default()
    }
}

#[test]
fn estimates_follow_the_pendulum_while_walking_turning_and_pushed() {
    let mut robot = LipmDouble::new(LipmParams::default());
    let s = measure_estimation_error(
        &mut robot,
        geometric(),
        AttitudeFeed::Truth,
        &plan(),
        DT,
        truth_frame,
    )
    .expect("runs");
    println!(
        "{}",
        format_summary(
            "LIPM double, ideal attitude, no noise, geometric contact",
            &s
        )
    );
    assert!(
        s.fell_at.is_none(),
        "0.3 N·s does not fell the stepping double"
    );
    assert!(s.walking.ticks > 500 && s.after_push.ticks > 100);
    let w = &s.walking;
    assert!(
        w.true_speed.rms() > 0.15,
        "it walks: {}",
        w.true_speed.rms()
    );
    // Exact kinematics and IMU: what is left is the half-tick delay of the velocity
    // (an average over the last tick) and the touchdown transients.
    assert!(w.com_height.rms() < 1e-9, "{}", w.com_height.rms());
    assert!(w.com_xy.rms() < 1e-9, "{}", w.com_xy.rms());
    assert!(
        w.velocity_forward.rms() < 0.015,
        "{}",
        w.velocity_forward.rms()
    );
    assert!(
        w.velocity_lateral.rms() < 0.015,
        "{}",
        w.velocity_lateral.rms()
    );
    assert!(
        w.capture_point_xy.rms() < 0.004,
        "{}",
        w.capture_point_xy.rms()
    );
    assert!(
        w.dynamic_stability.rms() < 0.004,
        "{}",
        w.dynamic_stability.rms()
    );
    // After a push the recovery steps accelerate the CoM harder (|c − p| up to the
    // step limit), and the half-tick delay grows with the acceleration.
    let p = &s.after_push;
    assert!(
        p.velocity_forward.rms() < 0.035,
        "{}",
        p.velocity_forward.rms()
    );
    assert!(
        p.velocity_lateral.rms() < 0.035,
        "{}",
        p.velocity_lateral.rms()
    );
    assert!(
        p.dynamic_stability.rms() < 0.006,
        "{}",
        p.dynamic_stability.rms()
    );

    // With force-sensed contact the swing foot hovering within 1 cm of the ground is
    // not support (the oracle counts it): the estimated polygon is smaller then.
    let mut robot = LipmDouble::new(LipmParams::default());
    let f = measure_estimation_error(
        &mut robot,
        CapturePointConfig::default(),
        AttitudeFeed::Truth,
        &plan(),
        DT,
        truth_frame,
    )
    .expect("runs");
    println!(
        "{}",
        format_summary("same, force-sensed contact (default)", &f)
    );
    assert!(f.walking.dynamic_stability.mean() < 0.0, "smaller polygon");
    assert!((f.walking.velocity_forward.rms() - w.velocity_forward.rms()).abs() < 0.005);
}

#[test]
fn kinematics_alone_and_a_noisy_imu_both_track() {
    for (label, est, noise) in [
        (
            "kinematics only",
            ComEstimatorConfig {
                use_imu: false,
                ..ComEstimatorConfig::default()
            },
            0.0,
        ),
        ("IMU noise 0.2 m/s²", ComEstimatorConfig::default(), 0.2),
    ] {
        let mut robot = LipmDouble::new(LipmParams {
            accel_noise: noise,
            ..LipmParams::default()
        });
        let cfg = CapturePointConfig {
            estimator: est,
            ..geometric()
        };
        let s = measure_estimation_error(
            &mut robot,
            cfg,
            AttitudeFeed::Truth,
            &plan(),
            DT,
            truth_frame,
        )
        .expect("runs");
        println!("{}", format_summary(label, &s));
        assert!(s.walking.velocity_forward.rms() < 0.025, "{label}");
        assert!(s.walking.velocity_lateral.rms() < 0.025, "{label}");
        assert!(s.after_push.dynamic_stability.rms() < 0.006, "{label}");
    }
}

#[test]
fn a_push_beyond_the_step_limit_fells_the_double_and_the_check_sees_it_coming() {
    let mut robot = LipmDouble::new(LipmParams::default());
    let mut cp = CapturePointIndicator::new(CapturePointConfig::default());
    let mut zmp = ZmpIndicator::new(ZmpConfig::default());
    init(&mut cp, robot.info(), DT).expect("cp");
    init(&mut zmp, robot.info(), DT).expect("zmp");
    let mut out_cp = vec![0.0; cp.signal_names().len()];
    let mut out_z = vec![0.0; zmp.signal_names().len()];
    let mut obs = Observation {
        dt: DT,
        ..Observation::default()
    };
    let mut tau_cp_before_push: f64 = 0.0;
    let mut tau_cp_max_after: f64 = 0.0;
    let mut zmp_tau_walking: f64 = 0.0;
    let mut margin_after = f64::INFINITY;
    let mut fell = None;
    for tick in 0..600u64 {
        let t = tick as f64 * DT;
        obs.raw.clone_from(robot.readings());
        let truth = robot.ground_truth();
        obs.attitude = Some(AttitudeEstimate {
            roll: truth.roll,
            pitch: truth.pitch,
            ..AttitudeEstimate::default()
        });
        let tc = cp.update(&obs, &mut out_cp);
        let tz = zmp.update(&obs, &mut out_z);
        assert!((0.0..=1.0).contains(&tc) && (0.0..=1.0).contains(&tz));
        if truth.fallen && fell.is_none() {
            fell = Some(t);
        }
        if (1.0..4.0).contains(&t) {
            zmp_tau_walking = zmp_tau_walking.max(tz);
            // The CoP is at the stance sole's centre: 3 cm from the long edges.
            assert!((out_z[0] - 0.03).abs() < 1e-9, "zmp distance {}", out_z[0]);
        }
        if t < 4.0 {
            tau_cp_before_push = tau_cp_before_push.max(tc);
        }
        if t > 4.0 && fell.is_none() {
            tau_cp_max_after = tau_cp_max_after.max(tc);
            margin_after = margin_after.min(out_cp[0]);
        }
        if tick == (4.0 / DT) as u64 {
            robot
                .apply(&upright_core::Disturbance::Push(Push {
                    point: "trunk_rear".into(),
                    impulse: 2.0,
                    duration: 0.01,
                }))
                .expect("push");
        }
        robot
            .step(&MotionCommand::walk([0.5, 0.0, 0.0]))
            .expect("step");
    }
    let fell = fell.expect("a 2 N·s push fells the double");
    assert!(
        zmp_tau_walking < 0.05,
        "ZMP quiet while walking: {zmp_tau_walking}"
    );
    assert!(
        tau_cp_max_after > 0.9,
        "capture point far outside: {tau_cp_max_after}"
    );
    assert!(margin_after < -0.1, "{margin_after}");
    assert!(fell > 4.0);
    // After the fall no sole is loaded: the ZMP indicator reports instability.
    assert!(zmp.state().tau > 0.9, "{}", zmp.state().tau);
    let _ = tau_cp_before_push;
}

#[test]
fn garbage_input_keeps_tau_in_the_unit_interval() {
    let robot = LipmDouble::new(LipmParams::default());
    let mut cp = CapturePointIndicator::new(CapturePointConfig::default());
    let mut zmp = ZmpIndicator::new(ZmpConfig::default());
    init(&mut cp, robot.info(), DT).expect("cp");
    init(&mut zmp, robot.info(), DT).expect("zmp");
    let mut out_cp = vec![0.0; cp.signal_names().len()];
    let mut out_z = vec![0.0; zmp.signal_names().len()];
    let good = robot.readings().clone();
    let bad_values = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        1e300,
        -1e300,
        0.0,
    ];
    let mut obs = Observation {
        dt: DT,
        raw: good.clone(),
        ..Observation::default()
    };
    for round in 0..400 {
        obs.raw.clone_from(&good);
        obs.attitude = None;
        let x = bad_values[round % bad_values.len()];
        match round % 8 {
            0 => obs.raw.joint_positions[round % 15] = x,
            1 => obs.raw.imu.accel_x = x,
            2 => obs.raw.imu.accel_z = Some(x),
            3 => {
                obs.raw.feet = Some([
                    FootForceReading {
                        normal_force: x,
                        cop_x: x,
                        cop_y: 0.0,
                    },
                    FootForceReading::default(),
                ]);
            }
            4 => {
                obs.attitude = Some(AttitudeEstimate {
                    roll: x,
                    pitch: -x,
                    ..AttitudeEstimate::default()
                });
            }
            5 => obs.raw.joint_positions.clear(),
            6 => obs.raw.feet = None,
            _ => {} // a good tick between bad ones
        }
        let tc = cp.update(&obs, &mut out_cp);
        let tz = zmp.update(&obs, &mut out_z);
        assert!(
            tc.is_finite() && (0.0..=1.0).contains(&tc),
            "round {round}: cp τ {tc}"
        );
        assert!(
            tz.is_finite() && (0.0..=1.0).contains(&tz),
            "round {round}: zmp τ {tz}"
        );
    }
    // And it recovers: good ticks give finite estimates again.
    for _ in 0..5 {
        obs.raw.clone_from(&good);
        obs.attitude = None;
        cp.update(&obs, &mut out_cp);
    }
    assert!(cp.estimate().valid);
    assert!(out_cp[0].is_finite(), "dynamic stability {}", out_cp[0]);
    assert!(out_cp[6].is_finite(), "velocity {}", out_cp[6]);
}

#[test]
fn filter_gains_follow_the_control_rate() {
    let robot = LipmDouble::new(LipmParams::default());
    let mut z = ZmpIndicator::new(ZmpConfig::default());
    init(&mut z, robot.info(), 0.012).expect("zmp");
    let (zeta, gamma) = z.filter_gains();
    assert!((zeta - 0.15).abs() < 1e-12 && (gamma - 0.91).abs() < 1e-12);
    init(&mut z, robot.info(), 0.024).expect("zmp");
    let (zeta, gamma) = z.filter_gains();
    assert!((zeta - (1.0 - 0.85f64.powi(2))).abs() < 1e-12);
    assert!((gamma - 0.91f64.powi(2)).abs() < 1e-12);
}
