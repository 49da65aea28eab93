//! Faults in the signal path (NaN or ∞ readings, a frozen IMU, a saturated gyro,
//! dropped ticks, garbage joint angles and foot forces): every indicator and reflex
//! of the default pipeline and the capture step stays finite and bounded — τ and
//! activations in [0, 1], the slow-down speed scale in [0.5, 1], any step request
//! finite and within the robot's reach — and the faults are reported as signals.
//! (Random streams rarely give the capture step the steady walking it learns from,
//! so it seldom asks for a step here; its behaviour on broken readings of a walking
//! robot is tested in `tests/capture_step_lipm.rs`.)
//! Property tests over random input streams.

mod common;

use std::path::Path;
use std::sync::OnceLock;

use proptest::prelude::*;
use upright_core::{
    Built, FootForceReading, GaitReading, ImuReading, Pipeline, PluginKind, RawReadings, Robot,
    RobotInfo, Run, Scenario,
};
use upright_plugins::{AttitudeLearner, LearnerConfig};
use upright_test_support::lipm_double::{LipmDouble, LipmParams};

const DT: f64 = 0.012;

/// A model learned on the physics-free double, written once per test binary.
fn model_path() -> &'static Path {
    static PATH: OnceLock<std::path::PathBuf> = OnceLock::new();
    PATH.get_or_init(|| {
        let s = Scenario::from_str_at(
            r#"Scenario(
                name: "learn_synthetic",
                robot: (type: "synthetic"),
                sensors: [(id: "fusion", type: "attitude_fusion")],
                command: [(t: 0.0, target: (0.0, 0.0, 0.0)), (t: 2.0, target: (0.5, 0.0, 0.0))],
                duration: 30.0,
            )"#,
            Path::new("learn.ron"),
        )
        .expect("scenario");
        let mut run = Run::from_scenario(&s, upright::registry().expect("registry")).expect("run");
        let mut learner =
            AttitudeLearner::new("synthetic-v1", LearnerConfig::default(), DT).expect("learner");
        while run.step() {
            learner.observe_observation(run.pipeline().observation());
        }
        let path =
            std::env::temp_dir().join(format!("upright_faults_model_{}.ron", std::process::id()));
        learner
            .finish()
            .expect("model")
            .save_atomic(&path)
            .expect("save");
        path
    })
}

/// The robot info of a double with kinematics, soles and foot sensors, claiming the
/// synthetic robot's model key so the learned model is accepted.
fn robot_info() -> RobotInfo {
    let mut info = LipmDouble::new(LipmParams {
        step_requests: true,
        ..LipmParams::default()
    })
    .info()
    .clone();
    info.model_key = "synthetic-v1".into();
    info
}

fn build(kind: PluginKind, name: &str, config: &str) -> Built {
    common::build_plugin(kind, name, config, DT)
}

fn pipeline(info: &RobotInfo) -> Pipeline {
    let model = format!("(model: {:?})", model_path().display().to_string());
    let sensor = |n, c| match build(PluginKind::Sensor, n, c) {
        Built::Sensor(s) => s,
        _ => unreachable!(),
    };
    let ind = |n, c| match build(PluginKind::Indicator, n, c) {
        Built::Indicator(s) => s,
        _ => unreachable!(),
    };
    let refl = |n, c| match build(PluginKind::Reflex, n, c) {
        Built::Reflex(s) => s,
        _ => unreachable!(),
    };
    Pipeline::new(
        info,
        DT,
        Path::new("."),
        vec![("fusion".into(), sensor("attitude_fusion", ""))],
        vec![
            ("attitude".into(), ind("attitude", &model)),
            ("zmp".into(), ind("zmp", "")),
            ("cp".into(), ind("capture_point", "")),
            ("tilt".into(), ind("tilt_threshold", "")),
        ],
        vec![
            ("slow".into(), refl("slow_down", "")),
            ("step".into(), refl("capture_step", "")),
            (
                "stop".into(),
                refl(
                    "stop_walk",
                    r#"(crouch: Dynamic(signal: "cp.dynamic_stability", reference_distance: 0.03, min_depth: 0.2, max_depth: 1.0))"#,
                ),
            ),
        ],
    )
    .expect("pipeline")
}

/// A value that is usually plausible and sometimes broken.
fn value(scale: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -scale..scale,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e300),
        1 => Just(-1e300),
        1 => Just(0.0),
    ]
}

#[derive(Clone, Debug)]
struct Tick {
    imu: [f64; 6],
    phase: f64,
    speed: [f64; 3],
    walking: bool,
    joints: Vec<f64>,
    feet: Option<[f64; 6]>,
    /// How the tick's timestamp advances: 1 normal, 0 repeated, 2+ dropped ticks.
    advance: u64,
    /// Repeat the previous IMU sample (a frozen sensor).
    frozen: bool,
    /// Gyros pinned at their range limit (±300 °/s).
    saturated: bool,
}

fn tick(joints: usize) -> impl Strategy<Value = Tick> {
    (
        [
            value(30.0),
            value(30.0),
            value(30.0),
            value(10.0),
            value(10.0),
            value(10.0),
        ],
        value(4.0),
        [value(1.2), value(1.2), value(1.2)],
        any::<bool>(),
        prop::collection::vec(value(2.0), joints..=joints),
        prop::option::of([
            value(40.0),
            value(0.1),
            value(0.1),
            value(40.0),
            value(0.1),
            value(0.1),
        ]),
        prop_oneof![6 => Just(1u64), 1 => Just(0u64), 1 => 2u64..6],
        prop::bool::weighted(0.1),
        prop::bool::weighted(0.1),
    )
        .prop_map(
            |(imu, phase, speed, walking, joints, feet, advance, frozen, saturated)| Tick {
                imu,
                phase,
                speed,
                walking,
                joints,
                feet,
                advance,
                frozen,
                saturated,
            },
        )
}

fn check_stream(ticks: &[Tick]) -> Result<(), TestCaseError> {
    let info = robot_info();
    let mut p = pipeline(&info);
    let layout = p.layout().clone();
    let idx = |n: &str| layout.names().iter().position(|x| x == n).expect(n);
    let slow_scale = idx("slow.speed_scale");
    let fusion_fault = idx("fusion.fault");
    let mut k = 0u64;
    let mut prev = ImuReading::default();
    for (i, t) in ticks.iter().enumerate() {
        k += t.advance;
        let mut imu = ImuReading {
            accel_x: t.imu[0],
            accel_y: t.imu[1],
            accel_z: Some(t.imu[2]),
            gyro_roll: t.imu[3],
            gyro_pitch: t.imu[4],
            gyro_yaw: Some(t.imu[5]),
        };
        if t.frozen {
            imu = prev;
        }
        if t.saturated {
            imu.gyro_roll = 300f64.to_radians();
            imu.gyro_pitch = -300f64.to_radians();
        }
        prev = imu;
        let raw = RawReadings {
            t: k as f64 * DT,
            imu,
            joint_positions: t.joints.clone(),
            joint_torques: Vec::new(),
            feet: t.feet.map(|f| {
                [
                    FootForceReading {
                        normal_force: f[0],
                        cop_x: f[1],
                        cop_y: f[2],
                    },
                    FootForceReading {
                        normal_force: f[3],
                        cop_x: f[4],
                        cop_y: f[5],
                    },
                ]
            }),
            gait: GaitReading {
                phase: t.phase,
                speed: t.speed,
                walking: t.walking,
                period: k / 48,
            },
        };
        let cmd = p.tick(i as u64, &raw, [0.5, 0.0, 0.0]);
        for (j, tau) in p.tau().iter().enumerate() {
            prop_assert!(
                tau.is_finite() && (0.0..=1.0).contains(tau),
                "tick {i}: τ[{j}] = {tau}"
            );
        }
        let limits = info.stepping.expect("the double honours step requests");
        for o in p.reflex_outputs() {
            prop_assert!(o.activation.is_finite() && (0.0..=1.0).contains(&o.activation));
            if let Some(r) = o.step {
                // A step request is finite and within the robot's reach.
                prop_assert!(r.is_valid(), "tick {i}: {r:?}");
                prop_assert!(
                    r.landing[0].abs() <= limits.max_length + 1e-9,
                    "tick {i}: {r:?}"
                );
                let side = r.leg.side_sign() * r.landing[1];
                prop_assert!(
                    side >= limits.min_width - 1e-9 && side <= limits.max_width + 1e-9,
                    "tick {i}: {r:?}"
                );
            }
            prop_assert!((0.0..=1.0).contains(&o.speed_scale) && (0.0..=1.0).contains(&o.crouch));
        }
        let s = p.signals()[slow_scale];
        prop_assert!((0.5..=1.0).contains(&s), "tick {i}: slow-down scale {s}");
        prop_assert!((0.0..=1.0).contains(&cmd.speed_scale) && (0.0..=1.0).contains(&cmd.crouch));
        prop_assert!(cmd.target.iter().all(|v| v.is_finite() && v.abs() <= 1.0));
        prop_assert!(
            cmd.step.is_none_or(|r| r.is_valid()),
            "tick {i}: {:?}",
            cmd.step
        );
        let non_finite = t.imu.iter().any(|v| !v.is_finite()) && !t.frozen && !t.saturated;
        if non_finite {
            let f = p.signals()[fusion_fault];
            prop_assert!(f >= 1.0, "tick {i}: NaN reading not flagged (fault = {f})");
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn pipeline_stays_bounded_on_arbitrary_streams(ticks in prop::collection::vec(tick(12), 1..400)) {
        check_stream(&ticks)?;
    }
}

#[test]
fn long_fault_bursts_then_recovery() {
    // 2 s of NaN, then plausible readings: everything bounded throughout.
    let good = Tick {
        imu: [0.0, 0.0, 9.81, 0.0, 0.0, 0.0],
        phase: 0.0,
        speed: [0.5, 0.0, 0.0],
        walking: true,
        joints: vec![0.0; 12],
        feet: Some([10.0, 0.0, 0.0, 10.0, 0.0, 0.0]),
        advance: 1,
        frozen: false,
        saturated: false,
    };
    let bad = Tick {
        imu: [f64::NAN; 6],
        ..good.clone()
    };
    let mut ticks = vec![good.clone(); 100];
    ticks.extend(vec![bad; 170]);
    ticks.extend(vec![good; 300]);
    check_stream(&ticks).expect("bounded");
}
