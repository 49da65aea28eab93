//! The simulated robot's impact measures (`upright_core::impact`): nothing hits
//! while it stands, and a hard push makes a link other than the feet touch first and
//! loads the top links. (That measuring changes no trajectory is checked on the
//! shipped scenarios' outputs against the build before it.)

use upright_core::{Disturbance, ImpactSample, MotionCommand, Push, Robot};
use upright_robots::{JuppOptions, JuppRobot};

fn robot() -> JuppRobot {
    JuppRobot::default_robot(JuppOptions::default()).expect("default robot")
}

/// Steps `secs` with `cmd` and returns every tick's sample.
fn run(r: &mut JuppRobot, cmd: &MotionCommand, secs: f64) -> Vec<ImpactSample> {
    (0..(secs / 0.012).round() as usize)
        .map(|_| {
            r.step(cmd).expect("step");
            r.impact().expect("jupp measures impacts").clone()
        })
        .collect()
}

#[test]
fn standing_nothing_hits_and_the_trunk_feels_gravity() {
    let mut r = robot();
    let stand = MotionCommand {
        stop: true,
        ..MotionCommand::default()
    };
    let samples = run(&mut r, &stand, 3.0);
    let n = r.info().joint_names.len();
    for s in &samples[100..] {
        assert_eq!(s.first_touch, None);
        assert_eq!(s.top_force_n, 0.0);
        assert!(
            (s.trunk_accel_m_s2 - 9.81).abs() < 0.5,
            "{}",
            s.trunk_accel_m_s2
        );
        assert_eq!(s.joint_torque_nm.len(), n);
        assert!(s.joint_torque_nm.iter().all(|t| t.is_finite() && *t >= 0.0));
    }
}

#[test]
fn a_fall_touches_first_with_a_limb_and_hits_the_top() {
    let mut r = robot();
    let walk = MotionCommand::walk([0.5, 0.0, 0.0]);
    run(&mut r, &walk, 4.0);
    r.apply(&Disturbance::Push(Push {
        point: "trunk_left".into(),
        impulse: 1.5,
        duration: 0.05,
    }))
    .expect("push");
    let samples = run(&mut r, &walk, 3.0);
    assert!(r.ground_truth().fallen, "1.5 N·s fells Jupp");
    let touches: Vec<&(String, f64)> = samples
        .iter()
        .filter_map(|s| s.first_touch.as_ref())
        .collect();
    let (link, speed) = touches.first().expect("a first touch");
    assert!(!link.ends_with("foot"), "{link}");
    assert!(speed.is_finite() && *speed > 0.1, "{link} at {speed} m/s");
    let peak = samples.iter().map(|s| s.top_force_n).fold(0.0, f64::max);
    assert!(peak > 10.0, "the trunk lands: {peak} N");
    let accel = samples
        .iter()
        .map(|s| s.trunk_accel_m_s2)
        .fold(0.0, f64::max);
    assert!(accel > 30.0, "an impact, not standing: {accel} m/s²");
}

#[test]
fn the_top_links_are_the_trunk_and_what_reaches_highest() {
    assert_eq!(
        robot().top_links(),
        ["trunk"],
        "Jupp's trunk reaches highest"
    );
    let ctx = upright_core::BuildContext {
        seed: 1,
        control_dt: 0.012,
        physics_dt: 0.001,
        base_dir: std::path::Path::new("."),
    };
    let op3 = upright_robots::jupp_plugin::JuppConfig::default()
        .build_preset(&ctx, upright_robots::jupp_plugin::OP3)
        .expect("op3");
    assert_eq!(op3.top_links(), ["body_link", "head_tilt_link"]);
}
