//! Leg IK against the URDF forward kinematics, and the description loader's errors.

use nalgebra::{Point3, Vector3};
use upright_robots::jupp_description::{JUPP_RON, JUPP_URDF, JointRole, LegJoint, parse_urdf};
use upright_robots::leg_ik::rot_y;
use upright_robots::{
    JuppDescription, KinematicTree, LegInterface, LegKinematics, RobotBuildError,
};

fn setup() -> (JuppDescription, KinematicTree, LegKinematics) {
    let desc = JuppDescription::parse(JUPP_RON, "jupp.ron").expect("ron");
    let urdf = parse_urdf(JUPP_URDF, "jupp.urdf").expect("urdf");
    let tree = KinematicTree::new(&urdf, &desc, "jupp.urdf").expect("tree");
    let legs = LegKinematics::new(&tree, &desc, "jupp.urdf").expect("legs");
    (desc, tree, legs)
}

#[test]
fn ik_then_fk_reaches_the_leg_interface_target() {
    let (desc, tree, legs) = setup();
    let mut poses = Vec::new();
    let mut worst: f64 = 0.0;
    for (k, li) in [
        LegInterface {
            extension: 0.07,
            ..LegInterface::default()
        },
        LegInterface {
            extension: 0.15,
            leg_pitch: -0.3,
            leg_roll: 0.1,
            leg_yaw: 0.2,
            ..LegInterface::default()
        },
        LegInterface {
            extension: 0.1,
            leg_pitch: 0.25,
            leg_roll: -0.12,
            leg_yaw: -0.3,
            foot_roll: 0.05,
            foot_pitch: -0.1,
        },
    ]
    .iter()
    .enumerate()
    {
        for side in 0..2 {
            let (lean, trunk) = (0.05 * k as f64, 0.1 * k as f64);
            let q6 = legs.leg_joints(side, li, lean, trunk);
            let mut q = vec![0.0; desc.joints.len()];
            for (j, role) in LegJoint::ALL.iter().enumerate() {
                let r = if side == 0 {
                    JointRole::LeftLeg(*role)
                } else {
                    JointRole::RightLeg(*role)
                };
                q[desc.joint_index(r).expect("role")] = q6[j];
            }
            q[desc.joint_index(JointRole::TrunkPitch).expect("trunk")] = trunk;
            tree.link_poses(&q, &mut poses);
            // Expected ankle position in the trunk frame.
            let (ankle_l, foot_l) = legs.interface_to_ankle(side, li);
            let hip = legs.pelvis_in_trunk(trunk) * Point3::from(legs.legs[side].hip);
            let want = hip.coords + rot_y(-lean) * ankle_l;
            let foot = poses[tree.feet[side]];
            let got = foot.translation.vector;
            worst = worst.max((got - want).norm());
            let want_rot = rot_y(-lean) * foot_l;
            let err = (foot.rotation.to_rotation_matrix().matrix() - want_rot).norm();
            assert!(
                err < 1e-9,
                "side {side} case {k}: foot rotation off by {err}"
            );
        }
    }
    assert!(worst < 1e-9, "ankle position off by {worst} m");
}

#[test]
fn knee_bends_forward_and_straight_leg_is_reachable() {
    let (_, _, legs) = setup();
    let q = legs.leg_joints(
        0,
        &LegInterface {
            extension: 0.1,
            ..LegInterface::default()
        },
        0.0,
        0.0,
    );
    assert!(q[3] > 0.5, "knee {}", q[3]);
    assert!(
        q[2] < 0.0 && q[4] < 0.0,
        "hip and ankle pitch compensate: {q:?}"
    );
    let q = legs.leg_joints(0, &LegInterface::default(), 0.0, 0.0);
    assert!(q.iter().all(|v| v.abs() < 1e-3), "{q:?}");
    let _ = Vector3::<f64>::zeros();
}

#[test]
fn description_errors_name_file_and_field() {
    let bad = JUPP_RON.replace("sole_size: (0.10, 0.06)", "sole_size: (-0.10, 0.06)");
    let e = JuppDescription::parse(&bad, "my.ron").expect_err("must be an error");
    let msg = e.to_string();
    assert!(msg.contains("my.ron") && msg.contains("sole_size"), "{msg}");
    let bad = JUPP_RON.replace("trunk_link:", "trunk_lnk:");
    let e = JuppDescription::parse(&bad, "my.ron").expect_err("must be an error");
    assert!(matches!(e, RobotBuildError::Parse { .. }), "{e}");
    assert!(e.to_string().contains("my.ron:"), "{e}");
    let bad = JUPP_RON.replace("stiffness: 60.0", "stiffness: 0.0");
    let e = JuppDescription::parse(&bad, "my.ron").expect_err("must be an error");
    assert!(e.to_string().contains("leg_servo.stiffness"), "{e}");
    let urdf = JUPP_URDF.replace("name=\"l_knee\"", "name=\"l_knee_x\"");
    let desc = JuppDescription::parse(JUPP_RON, "jupp.ron").expect("ron");
    let u = parse_urdf(&urdf, "x.urdf").expect("urdf parses");
    let e = KinematicTree::new(&u, &desc, "x.urdf").expect_err("must be an error");
    assert!(
        e.to_string().contains("x.urdf") && e.to_string().contains("l_knee"),
        "{e}"
    );
}

#[test]
fn embedded_gait_and_imu_are_the_documented_defaults() {
    let desc = JuppDescription::parse(JUPP_RON, "jupp.ron").expect("ron");
    assert_eq!(desc.gait, upright_robots::GaitParams::default());
    assert_eq!(desc.imu, upright_robots::imu_model::ImuParams::default());
}

/// Every encoder angle Jupp reads while walking is a whole number of counts, so the
/// forward kinematics looks up every joint's half-angle `sin_cos` (no libm call).
#[test]
fn walking_readings_are_looked_up_in_the_half_angle_tables() {
    use upright_core::{MotionCommand, Robot};
    let (_, tree, _) = setup();
    let mut robot = upright_robots::JuppRobot::default_robot(upright_robots::JuppOptions {
        seed: 3,
        ..upright_robots::JuppOptions::default()
    })
    .expect("robot");
    let cmd = MotionCommand {
        target: [0.5, 0.1, 0.3],
        ..MotionCommand::default()
    };
    let (mut hits, mut misses) = (0usize, 0usize);
    for _ in 0..200 {
        robot.step(&cmd).expect("step");
        for (i, &q) in robot.readings().joint_positions.iter().enumerate() {
            let t = tree
                .half_angle_table(i)
                .expect("every Jupp joint has an encoder");
            match t.lookup(q) {
                Some(_) => hits += 1,
                // −0 reads as no count bit for bit; `sin_cos` is called, as before.
                None if q.to_bits() == (-0.0f64).to_bits() => {}
                None => misses += 1,
            }
        }
    }
    assert!(hits > 0);
    assert_eq!(
        misses,
        0,
        "{misses} of {} readings not in the table",
        hits + misses
    );
}

/// A run's body pass (which remembers its last forward-kinematics pass) gives the
/// numbers of a full pass bit for bit: over walking readings (where some joints read
/// the same count as one tick earlier, so links are kept), with the passes of two
/// kinematics of different trees called in turn, and after a pass is cloned (a trial
/// branching from a warm state).
#[test]
fn remembered_passes_equal_full_passes_bit_for_bit() {
    use upright_core::{Kinematics, MotionCommand, Robot};
    let (_, tree, _) = setup();
    let mut other_tree = tree.clone();
    for l in &mut other_tree.links {
        l.mass *= 1.5;
        l.origin.translation.vector.x += 0.01;
    }
    let kin = [
        upright_robots::JuppKinematics::new(tree.clone()),
        upright_robots::JuppKinematics::new(other_tree),
    ];
    let mut passes = kin
        .each_ref()
        .map(|k| k.body_pass().expect("Jupp has a body pass"));
    let mut robot = upright_robots::JuppRobot::default_robot(upright_robots::JuppOptions {
        seed: 5,
        ..upright_robots::JuppOptions::default()
    })
    .expect("robot");
    let cmd = MotionCommand {
        target: [0.4, -0.1, 0.2],
        ..MotionCommand::default()
    };
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let mut poses = Vec::new();
    let mut last: Option<Vec<f64>> = None;
    let mut repeated = 0;
    for tick in 0..300 {
        robot.step(&cmd).expect("step");
        let q = robot.readings().joint_positions.clone();
        if let Some(l) = &last {
            repeated += l
                .iter()
                .zip(&q)
                .filter(|(a, b)| a.to_bits() == b.to_bits())
                .count();
        }
        // Every third tick twice in a row (all links kept), the other kinematics in
        // between on odd ticks.
        let order: &[usize] = match tick % 3 {
            0 => &[0, 0],
            1 => &[1, 0],
            _ => &[0],
        };
        if tick == 150 {
            passes[0] = passes[0].clone();
        }
        for &k in order {
            let t = kin[k].tree();
            let got = passes[k].body(&q);
            assert_eq!(got, kin[k].body_in_trunk(&q), "tick {tick} kinematics {k}");
            t.link_poses(&q, &mut poses);
            let com = t.com_from_poses(&poses);
            let soles = t.feet.map(|f| poses[f] * t.sole_offset);
            assert_eq!(
                bits(&got.com),
                bits(&[com.x, com.y, com.z]),
                "tick {tick} kinematics {k}"
            );
            for (s, sole) in soles.iter().enumerate() {
                let flat = |p: &nalgebra::Isometry3<f64>| {
                    let mut v = p.translation.vector.as_slice().to_vec();
                    v.extend_from_slice(p.rotation.coords.as_slice());
                    v
                };
                assert_eq!(
                    bits(&flat(&got.soles[s])),
                    bits(&flat(sole)),
                    "tick {tick} kinematics {k} sole {s}"
                );
            }
        }
        last = Some(q);
    }
    assert!(
        repeated > 1000,
        "only {repeated} repeated readings: the memory is not exercised"
    );
}
