//! Physical behaviour of the simulated Jupp: standing, sensors, kinematics, pushes,
//! walls, divergence, stop and crouch.

use nalgebra::{Point3, Vector3};
use upright_core::{Disturbance, MotionCommand, Push, Robot, RobotError, Wall};
use upright_robots::{JuppOptions, JuppRobot};

fn robot(seed: u64) -> JuppRobot {
    JuppRobot::default_robot(JuppOptions {
        seed,
        ..JuppOptions::default()
    })
    .expect("default robot")
}

fn stand() -> MotionCommand {
    MotionCommand {
        stop: true,
        ..MotionCommand::default()
    }
}

fn run(r: &mut JuppRobot, cmd: &MotionCommand, secs: f64) {
    for _ in 0..(secs / 0.012).round() as usize {
        r.step(cmd).expect("step");
    }
}

#[test]
fn body_has_the_papers_size_and_mass() {
    let mut r = robot(0);
    run(&mut r, &stand(), 0.012);
    let info = r.info();
    assert_eq!(info.joint_names.len(), 19);
    let kin = info.kinematics.clone().expect("kinematics");
    let _ = kin.com_in_trunk(&r.readings().joint_positions);
    let mass = r.physics_mass();
    assert!((mass - 2.3).abs() < 0.01, "mass {mass}");
    let sole = info.sole.expect("sole");
    assert_eq!((sole.length, sole.width), (0.10, 0.06));
    // Height: head top above the ground, standing with bent knees.
    let h = r.trunk_pose().translation.vector.z + 0.19;
    assert!(h > 0.55 && h < 0.62, "height {h}");
}

#[test]
fn stands_still_with_its_weight_on_the_feet() {
    let mut r = robot(1);
    run(&mut r, &stand(), 4.0);
    let g = r.ground_truth();
    assert!(!g.fallen && !g.body_contact);
    let feet = r.readings().feet.expect("feet");
    let total = feet[0].normal_force + feet[1].normal_force;
    assert!((total - 2.3 * 9.81).abs() < 1.0, "feet carry {total} N");
    for f in feet {
        assert!(f.cop_x.abs() < 0.05 && f.cop_y.abs() < 0.03, "{f:?}");
    }
    // Accelerometer: specific force of gravity, trunk pitched forward by the lean.
    let imu = r.readings().imu;
    let expect_x = -9.81 * g.pitch.sin();
    assert!(
        (imu.accel_x - expect_x).abs() < 0.4,
        "{} vs {expect_x}",
        imu.accel_x
    );
    assert!(
        g.pitch > 0.02,
        "the gait leans the trunk forward: {}",
        g.pitch
    );
    assert!(imu.gyro_roll.abs() < 0.05 && imu.gyro_pitch.abs() < 0.05);
    // True CoP inside the support polygon.
    let poly = r.support_polygon();
    assert!(poly.len() >= 4);
    let cop = g.cop.expect("cop");
    assert!(inside(&poly, cop), "{cop:?} {poly:?}");
}

fn inside(poly: &[[f64; 2]], p: [f64; 2]) -> bool {
    (0..poly.len()).all(|i| {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) >= -1e-9
    })
}

#[test]
fn forward_kinematics_matches_the_simulation() {
    let mut r = robot(2);
    run(&mut r, &MotionCommand::walk([0.3, 0.0, 0.2]), 4.0);
    let kin = r.info().kinematics.clone().expect("kinematics");
    let q = r.readings().joint_positions.clone();
    let trunk = r.trunk_pose();
    let com_t = kin.com_in_trunk(&q);
    let com_w = trunk * Point3::new(com_t[0], com_t[1], com_t[2]);
    let truth = r.ground_truth().com;
    let err = (com_w.coords - Vector3::new(truth[0], truth[1], truth[2])).norm();
    assert!(err < 0.004, "CoM from encoders off by {err} m");
    let soles = kin.soles_in_trunk(&q);
    let poly = r.support_polygon();
    // Every support-polygon vertex lies near one of the soles from FK.
    for v in &poly {
        let near = soles.iter().any(|s| {
            let w = trunk * s;
            let local = w.inverse() * Point3::new(v[0], v[1], 0.0);
            local.x.abs() < 0.056 && local.y.abs() < 0.036
        });
        assert!(near, "vertex {v:?} not on a sole");
    }
}

/// A robot floating free of the ground: gravity reversed briefly so it lifts off,
/// then off.
fn floating_robot() -> JuppRobot {
    let mut r = robot(3);
    r.set_gravity([0.0, 0.0, 1.0]);
    run(&mut r, &stand(), 0.2);
    r.set_gravity([0.0, 0.0, 0.0]);
    run(&mut r, &stand(), 0.05);
    assert!(r.ground_truth().cop.is_none(), "no ground contact");
    r
}

#[test]
fn push_delivers_exact_impulse() {
    for (point, dir, duration) in [
        ("trunk_front", [-1.0, 0.0], 0.01),
        ("trunk_rear", [1.0, 0.0], 0.001),
        ("trunk_left", [0.0, -1.0], 0.03),
        ("trunk_right", [0.0, 1.0], 0.01),
        ("arm_front", [-1.0, 0.0], 0.01),
        ("arm_rear", [1.0, 0.0], 0.005),
    ] {
        let mut r = floating_robot();
        let p0 = r.linear_momentum();
        let (_, _, yaw) = r.trunk_pose().rotation.euler_angles();
        let impulse = 0.4;
        r.apply(&Disturbance::Push(Push {
            point: point.into(),
            impulse,
            duration,
        }))
        .expect("push");
        run(&mut r, &stand(), 0.06);
        let dp = r.linear_momentum() - p0;
        // The push direction follows the body's heading.
        let (c, s) = (yaw.cos(), yaw.sin());
        let want = Vector3::new(c * dir[0] - s * dir[1], s * dir[0] + c * dir[1], 0.0);
        let horizontal = Vector3::new(dp.x, dp.y, 0.0);
        assert!(
            (horizontal.norm() - impulse).abs() < 0.003 * impulse && dp.z.abs() < 0.003 * impulse,
            "{point} {duration} s: Δp {dp:?} for {impulse} N·s"
        );
        let angle = horizontal.angle(&want).to_degrees();
        let limit = if point.starts_with("arm") { 2.0 } else { 1.0 };
        assert!(angle < limit, "{point}: direction off by {angle}°");
    }
}

#[test]
fn unknown_push_point_is_an_error() {
    let mut r = robot(0);
    let e = r
        .apply(&Disturbance::Push(Push {
            point: "nose".into(),
            impulse: 1.0,
            duration: 0.01,
        }))
        .expect_err("must be an error");
    assert!(matches!(e, RobotError::UnknownPushPoint { .. }), "{e}");
}

#[test]
fn a_hard_front_push_knocks_a_standing_robot_backward() {
    let mut r = robot(4);
    run(&mut r, &stand(), 2.0);
    r.apply(&Disturbance::Push(Push {
        point: "trunk_front".into(),
        impulse: 3.0,
        duration: 0.01,
    }))
    .expect("push");
    let mut fell = false;
    let mut min_pitch: f64 = 0.0;
    for _ in 0..300 {
        r.step(&stand()).expect("step");
        let g = r.ground_truth();
        min_pitch = min_pitch.min(g.pitch);
        fell |= g.fallen;
    }
    assert!(fell, "3 N·s from the front must fell the robot");
    assert!(min_pitch < -0.7, "it falls backward: min pitch {min_pitch}");
}

#[test]
fn absurd_push_is_reported_as_divergence_not_a_panic() {
    let mut r = robot(5);
    r.apply(&Disturbance::Push(Push {
        point: "trunk_left".into(),
        impulse: 1e6,
        duration: 0.001,
    }))
    .expect("push");
    let mut err = None;
    for _ in 0..20 {
        if let Err(e) = r.step(&stand()) {
            err = Some(e);
            break;
        }
    }
    assert!(matches!(err, Some(RobotError::Diverged { .. })), "{err:?}");
}

#[test]
fn walking_into_a_wall_stops_the_robot() {
    let mut r = robot(6);
    r.apply(&Disturbance::Wall(Wall {
        distance: 0.4,
        angle_deg: 0.0,
        height: 1.0,
    }))
    .expect("wall");
    let mut contact = false;
    for _ in 0..(20.0 / 0.012) as usize {
        r.step(&MotionCommand::walk([1.0, 0.0, 0.0])).expect("step");
        contact |= r.ground_truth().body_contact || r.trunk_pose().translation.x > 0.33;
    }
    let x = r.trunk_pose().translation.x;
    assert!(x < 0.4, "the robot passed the wall: x = {x}");
    assert!(contact, "it must reach the wall");
}

#[test]
fn stop_crouches_and_resumes() {
    let mut r = robot(7);
    run(&mut r, &MotionCommand::walk([0.5, 0.0, 0.0]), 6.0);
    let h_walk = r.ground_truth().trunk_height;
    let stop = MotionCommand {
        stop: true,
        crouch: 1.0,
        ..MotionCommand::walk([0.5, 0.0, 0.0])
    };
    run(&mut r, &stop, 2.0);
    let g = r.ground_truth();
    assert!(!g.fallen);
    assert!(!r.readings().gait.walking);
    assert!(
        h_walk - g.trunk_height > 0.02,
        "crouch lowers the trunk: {h_walk} → {}",
        g.trunk_height
    );
    let feet = r.readings().feet.expect("feet");
    assert!(
        feet[0].normal_force > 3.0 && feet[1].normal_force > 3.0,
        "both feet down: {feet:?}"
    );
    // The phase is frozen while stopped.
    let ph = r.readings().gait.phase;
    run(&mut r, &stop, 0.5);
    assert_eq!(r.readings().gait.phase, ph);
    run(&mut r, &MotionCommand::walk([0.5, 0.0, 0.0]), 6.0);
    assert!(r.readings().gait.walking);
    assert!(!r.ground_truth().fallen);
    assert!(r.readings().gait.speed[0] > 0.3, "speed ramps back up");
}

#[test]
fn imu_and_truth_signs_agree_after_a_side_push() {
    // trunk_left pushes to the right (−y): the trunk leans right, roll > 0.
    let mut r = robot(8);
    run(&mut r, &stand(), 2.0);
    let roll0 = r.ground_truth().roll;
    r.apply(&Disturbance::Push(Push {
        point: "trunk_left".into(),
        impulse: 0.4,
        duration: 0.01,
    }))
    .expect("push");
    let (mut max_gyro, mut max_roll, mut gyro_int) = (0.0f64, 0.0f64, 0.0);
    for _ in 0..12 {
        r.step(&stand()).expect("step");
        let g = r.ground_truth();
        max_roll = max_roll.max(g.roll - roll0);
        max_gyro = max_gyro.max(r.readings().imu.gyro_roll);
        gyro_int += r.readings().imu.gyro_roll * 0.012;
    }
    assert!(max_roll > 0.02, "leans right: {max_roll}");
    assert!(max_gyro > 0.3, "gyro sees the roll rate: {max_gyro}");
    let g = r.ground_truth();
    assert!(
        (gyro_int - (g.roll - roll0)).abs() < 0.3 * max_roll,
        "∫gyro {gyro_int} vs Δroll {}",
        g.roll - roll0
    );
    // Leaning right, the accelerometer's y reads +g·sin(roll) (slowly moving trunk).
    run(&mut r, &stand(), 0.0);
    let imu = r.readings().imu;
    assert!(
        imu.accel_y * g.roll > 0.0 || g.roll.abs() < 0.01,
        "{imu:?} roll {}",
        g.roll
    );
}
