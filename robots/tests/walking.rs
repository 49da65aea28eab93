//! Walking: the support speeds, the gait test sequence, the speed mapping.
//! The long tests are `#[ignore]`d; run them with
//! `cargo test -p upright-robots --release --test walking -- --ignored --nocapture`.

mod common;

use upright_core::scenario::target_at;
use upright_core::{MotionCommand, Robot};
use upright_robots::test_sequence::gait_test_sequence;
use upright_robots::walk_stats::walk;
use upright_robots::{JuppDescription, JuppOptions, JuppRobot};

fn robot(seed: u64) -> JuppRobot {
    JuppRobot::default_robot(JuppOptions {
        seed,
        ..JuppOptions::default()
    })
    .expect("robot")
}

fn support_grid() -> Vec<[f64; 3]> {
    let mut g = Vec::new();
    for vx in [-0.3, 0.0, 0.25, 0.5] {
        for vy in [-0.25, 0.0, 0.25] {
            for vt in [-1.0, -0.5, 0.0, 0.5, 1.0] {
                g.push([vx, vy, vt]);
            }
        }
    }
    g
}

#[test]
fn a_few_support_speeds_walk_and_go_the_commanded_way() {
    for (i, v) in [
        [0.5, 0.0, 0.0],
        [-0.3, 0.25, 0.0],
        [0.0, -0.25, 1.0],
        [0.25, 0.0, -0.5],
    ]
    .iter()
    .enumerate()
    {
        let mut r = robot(i as u64);
        let st = walk(&mut r, 12.0, 6.0, |_| MotionCommand::walk(*v)).expect("walk");
        assert_eq!(st.fell_at, None, "{v:?} fell");
        for axis in 0..3 {
            if v[axis] != 0.0 {
                assert!(
                    st.speed[axis] * v[axis] > 0.0,
                    "{v:?}: measured {:?}",
                    st.speed
                );
            }
        }
        // The trunk sways periodically with the gait.
        assert!(st.periods >= 8);
        assert!(
            st.roll_amplitude.0 > 0.005 && st.roll_amplitude.1 < 0.5 * st.roll_amplitude.0,
            "{st:?}"
        );
    }
}

#[test]
#[ignore = "60 × 30 s of simulation (about 4 min on 2 cores)"]
fn every_support_speed_walks_30_s() {
    let grid = support_grid();
    let fails: Vec<_> = std::thread::scope(|s| {
        let hs: Vec<_> = (0..2)
            .map(|k| {
                let grid = &grid;
                s.spawn(move || {
                    let mut f = Vec::new();
                    for (i, v) in grid.iter().enumerate().skip(k).step_by(2) {
                        let mut r = robot(i as u64);
                        let st =
                            walk(&mut r, 30.0, 10.0, |_| MotionCommand::walk(*v)).expect("walk");
                        if let Some(t) = st.fell_at {
                            f.push((*v, t));
                        }
                    }
                    f
                })
            })
            .collect();
        hs.into_iter()
            .flat_map(|h| h.join().expect("thread"))
            .collect()
    });
    assert!(fails.is_empty(), "fell: {fails:?}");
}

#[test]
#[ignore = "20 minutes of simulation (about 150 s)"]
fn walks_through_the_twenty_minute_gait_test_sequence() {
    let keys = gait_test_sequence(1200.0);
    let mut r = robot(1);
    let st = walk(&mut r, 1200.0, 0.0, |t| {
        MotionCommand::walk(target_at(&keys, t))
    })
    .expect("walk");
    assert_eq!(st.fell_at, None);
}

#[test]
#[ignore = "18 × 20 s of simulation"]
fn commanded_speed_maps_monotonically_to_measured_speed() {
    // Backward only to the support grid's -0.3 (docs/jupp.md, "Speed at full
    // command": the full backward command is not required to walk).
    let levels: [&[f64]; 3] = [
        &[-0.3, -0.15, 0.25, 0.5, 0.75, 1.0],
        &[-1.0, -0.5, -0.25, 0.25, 0.5, 1.0],
        &[-1.0, -0.5, -0.25, 0.25, 0.5, 1.0],
    ];
    let mut problems = Vec::new();
    for axis in 0..3 {
        let mut measured = Vec::new();
        for (i, l) in levels[axis].iter().enumerate() {
            let mut v = [0.0; 3];
            v[axis] = *l;
            let mut r = robot(i as u64);
            let st = walk(&mut r, 20.0, 8.0, |_| MotionCommand::walk(v)).expect("walk");
            if let Some(t) = st.fell_at {
                problems.push(format!("{v:?} fell at {t} s"));
            }
            measured.push(st.speed[axis]);
        }
        println!(
            "axis {axis}: commands {:?} → measured {measured:.3?}",
            levels[axis]
        );
        if !measured.windows(2).all(|w| w[1] > w[0]) {
            problems.push(format!("axis {axis} not monotonic: {measured:?}"));
        }
    }
    assert!(problems.is_empty(), "{problems:?}");
}

/// A walk longer than the ground tile (here a 2 m tile) stays on the ground: the tile
/// follows the robot. With a fixed tile the robot walks off its edge after about 1 m.
#[test]
fn ground_tile_follows_a_long_walk() {
    let mut r = JuppRobot::default_robot(JuppOptions {
        ground_half_size: 1.0,
        ..JuppOptions::default()
    })
    .expect("robot");
    let cmd = MotionCommand::walk([0.5, 0.0, 0.0]);
    for _ in 0..(20.0 / 0.012) as usize {
        r.step(&cmd).expect("step");
    }
    let x = r.trunk_pose().translation.x;
    assert!(x > 1.8, "walked only to x = {x:.2} m");
    assert!(!r.ground_truth().fallen, "fell at x = {x:.2} m");
    let c = r.ground_centre();
    assert!(
        c[0] >= 1.0 && c[0] <= x + 0.5,
        "tile centre {c:?}, trunk x {x:.2}"
    );
}

/// The OP3 with five-joint legs (no hip yaws) walks forward and sideways the
/// commanded way, and a turning command does not turn it: the gait cannot.
#[test]
fn five_joint_legs_walk_and_do_not_turn() {
    let (ron, urdf) = common::five_joint_op3();
    for (i, v) in [[0.5, 0.0, 0.0], [0.0, 0.25, 0.0], [0.25, 0.0, 1.0]]
        .iter()
        .enumerate()
    {
        let desc = JuppDescription::parse(&ron, "five.ron").expect("description");
        let mut r = JuppRobot::new(
            desc,
            &urdf,
            "five.urdf",
            JuppOptions {
                seed: i as u64,
                ..JuppOptions::default()
            },
        )
        .expect("robot");
        assert_eq!(r.info().max_speed[2], 0.0);
        let st = walk(&mut r, 12.0, 6.0, |_| MotionCommand::walk(*v)).expect("walk");
        assert_eq!(st.fell_at, None, "{v:?} fell");
        for axis in 0..2 {
            if v[axis] != 0.0 {
                assert!(st.speed[axis] * v[axis] > 0.0, "{v:?}: {:?}", st.speed);
            }
        }
        assert!(st.speed[2].abs() < 0.05, "{v:?} turns: {:?}", st.speed);
    }
}
