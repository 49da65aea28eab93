//! Estimation error of the `capture_point` check (CoM, CoM velocity, capture point,
//! dynamic stability) against ground truth, on the simulated Jupp robot while walking
//! and after pushes, and on the LIPM robot double for reference.
//!
//! ```text
//! cargo run --release -p upright-plugins --features jupp-example --example capture_point_error
//! ```
//!
//! Needs the `jupp-example` feature (it links `upright-robots`). Prints one table per
//! configuration: RMS and mean (bias) of estimate − truth, undisturbed walking and
//! within 1 s after each push.

use upright_core::{Push, Robot};
use upright_plugins::attitude_fusion::{AttitudeFusionConfig, AttitudeFusionSensor};
use upright_plugins::capture_point::CapturePointConfig;
use upright_plugins::com_estimator::ComEstimatorConfig;
use upright_plugins::estimation_error::{
    AttitudeFeed, ErrorPlan, TruthFrame, format_summary, measure_estimation_error,
};
use upright_plugins::ground_frame::heading;
use upright_plugins::support_estimate::SupportConfig;
use upright_robots::{JuppOptions, JuppRobot};

const DT: f64 = 0.012;

fn push(point: &str, impulse: f64) -> Push {
    Push {
        point: point.into(),
        impulse,
        duration: 0.01,
    }
}

fn jupp_frame(r: &JuppRobot) -> Option<TruthFrame> {
    let p = r.trunk_pose();
    let t = p.translation.vector;
    Some(TruthFrame {
        trunk_position: [t.x, t.y, t.z],
        heading: heading(&p),
    })
}

/// One line per blend time constant (and output low-pass): RMS errors while walking
/// and after pushes, with attitude_fusion.
fn sweep(plan: &ErrorPlan) -> Result<(), Box<dyn std::error::Error>> {
    println!(
        "T_blend  T_out | walking: v_fwd  v_lat  cp_xy  d_stab | push: v_fwd  v_lat  cp_xy  d_stab"
    );
    for (t, out) in [
        (0.0, 0.0),
        (0.05, 0.0),
        (0.1, 0.0),
        (0.2, 0.0),
        (0.4, 0.0),
        (0.1, 0.012),
        (0.1, 0.024),
        (0.2, 0.024),
    ] {
        let cfg = CapturePointConfig {
            estimator: ComEstimatorConfig {
                blend_time_constant: t,
                velocity_time_constant: out,
                ..ComEstimatorConfig::default()
            },
            ..CapturePointConfig::default()
        };
        let mut robot = JuppRobot::default_robot(JuppOptions {
            control_dt: DT,
            ..JuppOptions::default()
        })?;
        let feed = AttitudeFeed::Sensor(Box::new(AttitudeFusionSensor::new(
            AttitudeFusionConfig::default(),
            DT,
        )));
        let s = measure_estimation_error(&mut robot, cfg, feed, plan, DT, jupp_frame)?;
        let (w, p) = (&s.walking, &s.after_push);
        println!(
            "{t:7.3} {out:6.3} |        {:.4} {:.4} {:.4} {:.4} |      {:.4} {:.4} {:.4} {:.4}",
            w.velocity_forward.rms(),
            w.velocity_lateral.rms(),
            w.capture_point_xy.rms(),
            w.dynamic_stability.rms(),
            p.velocity_forward.rms(),
            p.velocity_lateral.rms(),
            p.capture_point_xy.rms(),
            p.dynamic_stability.rms()
        );
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let forward = [0.6, 0.0, 0.0];
    let plans = [
        (
            "walk forward (command 0.6), pushes that do not fell it",
            ErrorPlan {
                duration: 24.0,
                target: forward,
                ramp: 3.0,
                warmup: 5.0,
                pushes: vec![
                    (8.0, push("trunk_rear", 0.2)),
                    (12.0, push("trunk_left", 0.1)),
                    (16.0, push("trunk_front", 0.2)),
                    (20.0, push("trunk_right", 0.1)),
                ],
                after_push: 1.0,
            },
        ),
        (
            "walk forward (command 0.6), a push from the front that fells it",
            ErrorPlan {
                duration: 14.0,
                target: forward,
                ramp: 3.0,
                warmup: 5.0,
                pushes: vec![(8.0, push("trunk_front", 0.6))],
                after_push: 3.0,
            },
        ),
    ];
    let configs: [(&str, CapturePointConfig, bool); 4] = [
        (
            "default config, attitude_fusion",
            CapturePointConfig::default(),
            false,
        ),
        (
            "default config, true attitude",
            CapturePointConfig::default(),
            true,
        ),
        (
            "kinematics only (no IMU), attitude_fusion",
            CapturePointConfig {
                estimator: ComEstimatorConfig {
                    use_imu: false,
                    ..ComEstimatorConfig::default()
                },
                ..CapturePointConfig::default()
            },
            false,
        ),
        (
            "geometric contact (the oracle's polygon definition), attitude_fusion",
            CapturePointConfig {
                support: SupportConfig {
                    use_foot_sensors: false,
                    ..SupportConfig::default()
                },
                ..CapturePointConfig::default()
            },
            false,
        ),
    ];
    let only: Option<String> = std::env::args().nth(1);
    if only.as_deref() == Some("--sweep") {
        return sweep(&plans[0].1);
    }
    for (plan_name, plan) in &plans {
        for (cfg_name, cfg, truth) in &configs {
            if only
                .as_ref()
                .is_some_and(|o| !cfg_name.contains(o.as_str()))
            {
                continue;
            }
            let mut robot = JuppRobot::default_robot(JuppOptions {
                control_dt: DT,
                ..JuppOptions::default()
            })?;
            let feed = if *truth {
                AttitudeFeed::Truth
            } else {
                AttitudeFeed::Sensor(Box::new(AttitudeFusionSensor::new(
                    AttitudeFusionConfig::default(),
                    DT,
                )))
            };
            let t0 = std::time::Instant::now();
            let s = measure_estimation_error(&mut robot, cfg.clone(), feed, plan, DT, jupp_frame)?;
            let title = format!(
                "Jupp, {plan_name}; {cfg_name} ({} ticks, {:.1} s wall)",
                s.ticks,
                t0.elapsed().as_secs_f64()
            );
            println!("{}", format_summary(&title, &s));
            let _ = robot.ground_truth();
        }
    }
    Ok(())
}
