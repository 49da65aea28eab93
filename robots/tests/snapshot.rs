//! Determinism and snapshots: same seed → same trajectory bit for bit; a clone
//! stepped with the same commands gives the same readings as the original.

use upright_core::{Disturbance, MotionCommand, Push, Robot};
use upright_robots::{JuppOptions, JuppRobot};

fn robot(seed: u64) -> JuppRobot {
    JuppRobot::default_robot(JuppOptions {
        seed,
        ..JuppOptions::default()
    })
    .expect("robot")
}

fn cmd(k: usize) -> MotionCommand {
    let t = k as f64 * 0.012;
    MotionCommand::walk([0.4 * (0.3 * t).sin(), 0.1, 0.3 * (0.2 * t).cos()])
}

#[test]
fn same_seed_gives_the_same_trajectory_bit_for_bit() {
    let (mut a, mut b) = (robot(11), robot(11));
    let mut c = robot(12);
    let mut differs = false;
    for k in 0..250 {
        a.step(&cmd(k)).expect("a");
        b.step(&cmd(k)).expect("b");
        c.step(&cmd(k)).expect("c");
        assert_eq!(a.readings(), b.readings(), "tick {k}");
        assert_eq!(a.ground_truth(), b.ground_truth(), "tick {k}");
        differs |= a.readings().imu != c.readings().imu;
    }
    assert!(differs, "another seed gives other noise");
}

#[test]
fn clone_continues_bit_identically() {
    let mut a = robot(21);
    for k in 0..150 {
        a.step(&cmd(k)).expect("a");
    }
    a.apply(&Disturbance::Push(Push {
        point: "trunk_left".into(),
        impulse: 0.2,
        duration: 0.03,
    }))
    .expect("push");
    a.step(&cmd(150)).expect("a");
    // Snapshot in the middle of a push.
    let mut b = a.clone();
    let boxed: Box<dyn Robot> = Box::new(a.clone());
    let mut c = dyn_clone::clone_box(&*boxed);
    for k in 151..400 {
        a.step(&cmd(k)).expect("a");
        b.step(&cmd(k)).expect("b");
        c.step(&cmd(k)).expect("c");
        assert_eq!(a.readings(), b.readings(), "tick {k}");
        assert_eq!(a.readings(), c.readings(), "tick {k}");
        assert_eq!(a.ground_truth(), b.ground_truth(), "tick {k}");
    }
}

#[test]
fn reseeded_clone_sees_other_noise_but_same_physics_start() {
    let mut a = robot(31);
    for k in 0..50 {
        a.step(&cmd(k)).expect("a");
    }
    let mut b = a.clone();
    b.reseed(99);
    a.step(&cmd(50)).expect("a");
    b.step(&cmd(50)).expect("b");
    assert_ne!(a.readings().imu, b.readings().imu);
    assert_eq!(a.readings().joint_positions, b.readings().joint_positions);
}
