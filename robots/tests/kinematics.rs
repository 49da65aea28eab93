//! Leg IK against the URDF forward kinematics, and the description loader's errors.

mod common;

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

/// Description, tree and legs of a shipped robot.
fn robot(ron: &str, urdf: &str) -> (JuppDescription, KinematicTree, LegKinematics) {
    let desc = JuppDescription::parse(ron, "robot.ron").expect("ron");
    let urdf = parse_urdf(urdf, "robot.urdf").expect("urdf");
    let tree = KinematicTree::new(&urdf, &desc, "robot.urdf").expect("tree");
    let legs = LegKinematics::new(&tree, &desc, "robot.urdf").expect("legs");
    (desc, tree, legs)
}

/// The IK's joint angles put each foot, by the URDF's forward kinematics, where the
/// leg interface asks: the ankle point (where the ankle axes meet, wherever the foot
/// link's origin is) at the target, the foot turned as asked from its zero-pose
/// orientation (not turned, for five-joint legs). Returns the worst position error, m.
fn ik_then_fk_error(desc: &JuppDescription, tree: &KinematicTree, legs: &LegKinematics) -> f64 {
    ik_then_fk_error_within(desc, tree, legs, 1e-9)
}

/// [`ik_then_fk_error`], the foot's rotation allowed `rot_tol` off (Frobenius norm).
fn ik_then_fk_error_within(
    desc: &JuppDescription,
    tree: &KinematicTree,
    legs: &LegKinematics,
    rot_tol: f64,
) -> f64 {
    let n = desc.joints.len();
    let trunk_joint = desc.joint_index(JointRole::TrunkPitch);
    let mut zero = Vec::new();
    tree.link_poses(&vec![0.0; n], &mut zero);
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
            let lean = 0.05 * k as f64;
            let trunk = if trunk_joint.is_some() {
                0.1 * k as f64
            } else {
                0.0
            };
            let q6 = legs.leg_joints(side, li, lean, trunk);
            // Five-joint legs do not turn: the target is the unturned leg.
            let unturned = LegInterface {
                leg_yaw: 0.0,
                ..*li
            };
            let li = if legs.hip_yaw { li } else { &unturned };
            let mut q = vec![0.0; n];
            for (j, role) in LegJoint::ALL.iter().enumerate() {
                let r = if side == 0 {
                    JointRole::LeftLeg(*role)
                } else {
                    JointRole::RightLeg(*role)
                };
                match desc.joint_index(r) {
                    Some(i) => q[i] = q6[j],
                    None => assert_eq!(q6[j], 0.0, "a missing joint's angle"),
                }
            }
            if let Some(t) = trunk_joint {
                q[t] = trunk;
            }
            tree.link_poses(&q, &mut poses);
            let g = &legs.legs[side];
            // The ankle point in the foot link's frame, from the zero pose (legs
            // straight below the hips).
            let ankle0 =
                legs.pelvis_in_trunk(0.0) * Point3::from(g.hip - Vector3::z() * g.length());
            let foot0 = zero[tree.feet[side]];
            let ankle_in_foot = foot0.inverse() * ankle0;
            // Expected ankle position and foot rotation in the trunk frame.
            let (ankle_l, foot_l) = legs.interface_to_ankle(side, li);
            let hip = legs.pelvis_in_trunk(trunk) * Point3::from(g.hip);
            let want = hip.coords + rot_y(-lean) * ankle_l;
            let foot = poses[tree.feet[side]];
            let got = (foot * ankle_in_foot).coords;
            worst = worst.max((got - want).norm());
            let want_rot = rot_y(-lean) * foot_l;
            let turned = foot.rotation * foot0.rotation.inverse();
            let turned = turned.to_rotation_matrix();
            // A five-joint leg sets the sole's normal; its yaw is what the leg gives.
            let err = if legs.hip_yaw {
                (turned.matrix() - want_rot).norm()
            } else {
                (turned * Vector3::z() - want_rot * Vector3::z()).norm()
            };
            assert!(
                err < rot_tol,
                "side {side} case {k}: foot rotation off by {err}"
            );
        }
    }
    worst
}

#[test]
fn ik_then_fk_reaches_the_leg_interface_target() {
    let (desc, tree, legs) = setup();
    let worst = ik_then_fk_error(&desc, &tree, &legs);
    assert!(worst < 1e-9, "ankle position off by {worst} m");
}

/// The OP3's legs: axes against the IK's on several joints, hip roll and ankle roll
/// links offset from the hip and ankle points, no trunk joint. Its hip yaw axis passes
/// 0.1 mm from the hip point, which bounds what a turned leg can be off by.
#[test]
fn the_op3_legs_read_from_its_urdf_and_their_ik_reaches_its_targets() {
    use upright_robots::jupp_description::{OP3_RON, OP3_URDF};
    let (desc, tree, legs) = robot(OP3_RON, OP3_URDF);
    for (side, sign) in [(0, 1.0), (1, -1.0)] {
        let g = &legs.legs[side];
        assert!(
            (g.hip - Vector3::new(0.0001, 0.035 * sign, -0.0285)).norm() < 1e-12,
            "{:?}",
            g.hip
        );
        assert!((g.thigh - 0.11015).abs() < 1e-12 && (g.shank - 0.11).abs() < 1e-12);
    }
    // Yaw (about −z) and roll (−x) against the IK's on both legs; the pitch joints
    // against it on the right (hip, knee) and on the left (ankle).
    assert_eq!(legs.flip[0], [true, true, false, false, true, false]);
    assert_eq!(legs.flip[1], [true, true, true, true, false, false]);
    let worst = ik_then_fk_error(&desc, &tree, &legs);
    assert!(worst < 2e-4, "ankle position off by {worst} m");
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
            let soles = [0, 1].map(|k| poses[t.feet[k]] * t.sole_offset[k]);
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

/// `urdf` with the `<origin .../>` and `<axis .../>` of joint `joint` replaced.
fn with_joint(urdf: &str, joint: &str, origin: &str, axis: &str) -> String {
    let at = urdf
        .find(&format!("<joint name=\"{joint}\""))
        .expect("joint");
    let end = at + urdf[at..].find("</joint>").expect("end");
    let mut body = String::new();
    for line in urdf[at..end].lines() {
        let t = line.trim_start();
        if t.starts_with("<origin") {
            body.push_str(&format!("    <origin {origin}/>\n"));
        } else if t.starts_with("<axis") {
            body.push_str(&format!("    <axis xyz=\"{axis}\"/>\n"));
        } else {
            body.push_str(line);
            body.push('\n');
        }
    }
    format!("{}{}{}", &urdf[..at], body.trim_start(), &urdf[end..])
}

/// A leg whose joint frames are turned by `rpy` (as CAD exports write them) walks
/// the same: the knee's frame turned a quarter about z with its axis along its own
/// x (the trunk's y), and the ankle's turned back.
#[test]
fn joint_frames_turned_by_rpy_are_read_at_the_zero_pose() {
    let q = std::f64::consts::FRAC_PI_2;
    let urdf = with_joint(
        JUPP_URDF,
        "l_knee",
        &format!("xyz=\"0 0 -0.13\" rpy=\"0 0 {q}\""),
        "1 0 0",
    );
    let urdf = with_joint(
        &urdf,
        "l_ankle_pitch",
        &format!("xyz=\"0 0 -0.13\" rpy=\"0 0 -{q}\""),
        "0 1 0",
    );
    let (desc, tree, legs) = robot(JUPP_RON, &urdf);
    let (_, _, plain) = setup();
    assert_eq!(legs.flip, plain.flip);
    assert!((legs.legs[0].thigh - plain.legs[0].thigh).abs() < 1e-12);
    let worst = ik_then_fk_error(&desc, &tree, &legs);
    assert!(worst < 1e-9, "ankle position off by {worst} m");
}

/// As CAD exports write them, the quarter turns rounded to `1.5708`: read within the
/// IK's tolerance, the foot a few micrometres off.
#[test]
fn joint_frames_turned_by_a_rounded_quarter_turn_are_read_too() {
    let urdf = with_joint(
        JUPP_URDF,
        "l_knee",
        "xyz=\"0 0 -0.13\" rpy=\"0 0 1.5708\"",
        "1 0 0",
    );
    let urdf = with_joint(
        &urdf,
        "l_ankle_pitch",
        "xyz=\"0 0 -0.13\" rpy=\"0 0 -1.5708\"",
        "0 1 0",
    );
    let (desc, tree, legs) = robot(JUPP_RON, &urdf);
    let worst = ik_then_fk_error_within(&desc, &tree, &legs, 1e-4);
    assert!(worst < 1e-5, "ankle position off by {worst} m");
}

#[test]
fn a_leg_the_closed_form_ik_cannot_drive_is_refused_naming_the_joint() {
    let desc = JuppDescription::parse(JUPP_RON, "jupp.ron").expect("ron");
    let legs_of = |urdf: &str| {
        let u = parse_urdf(urdf, "x.urdf").expect("urdf");
        let tree = KinematicTree::new(&u, &desc, "x.urdf").expect("tree");
        LegKinematics::new(&tree, &desc, "x.urdf")
            .expect_err("refused")
            .to_string()
    };
    let e = legs_of(&with_joint(
        JUPP_URDF,
        "l_knee",
        "xyz=\"0 0 -0.13\" rpy=\"0 0 0\"",
        "0 0 1",
    ));
    assert!(
        e.starts_with("x.urdf: joint of link `l_shank` (Knee of the left leg) turns about (0.000, 0.000, 1.000)"),
        "{e}"
    );
    let e = legs_of(&with_joint(
        JUPP_URDF,
        "l_hip_pitch",
        "xyz=\"0 0 -0.01\" rpy=\"0 0 0\"",
        "0 1 0",
    ));
    assert!(
        e.contains("hip roll and hip pitch axes must intersect"),
        "{e}"
    );
    let e = legs_of(&with_joint(
        JUPP_URDF,
        "l_knee",
        "xyz=\"0.02 0 -0.13\" rpy=\"0 0 0\"",
        "0 1 0",
    ));
    assert!(
        e.contains("knee and ankle must lie straight below the hip"),
        "{e}"
    );
}

/// Five-joint legs (no hip yaw) are read from the hip roll down, reach their targets
/// unturned, and get a hip yaw of 0 whatever the leg yaw asked.
#[test]
fn five_joint_legs_are_driven_without_turning() {
    let (ron, urdf) = common::five_joint_op3();
    let (desc, tree, legs) = robot(&ron, &urdf);
    assert!(!legs.hip_yaw);
    let six = robot(
        upright_robots::jupp_description::OP3_RON,
        upright_robots::jupp_description::OP3_URDF,
    )
    .2;
    for side in 0..2 {
        // The hip point is where roll and pitch meet, with or without the yaw.
        assert!((legs.legs[side].hip - six.legs[side].hip).norm() < 1e-12);
        assert_eq!(legs.legs[side].thigh, six.legs[side].thigh);
        assert_eq!(legs.legs[side].shank, six.legs[side].shank);
        assert_eq!(legs.flip[side][1..], six.flip[side][1..]);
    }
    let worst = ik_then_fk_error(&desc, &tree, &legs);
    // No yaw axis to miss the hip point: exact.
    assert!(worst < 1e-9, "ankle position off by {worst} m");
    let li = LegInterface {
        extension: 0.1,
        leg_pitch: 0.2,
        leg_roll: 0.05,
        leg_yaw: 0.4,
        ..LegInterface::default()
    };
    let q = legs.leg_joints(0, &li, 0.1, 0.0);
    let unturned = legs.leg_joints(0, &LegInterface { leg_yaw: 0.0, ..li }, 0.1, 0.0);
    assert_eq!(q, unturned);
    assert_eq!(q[0], 0.0);
}

/// A hip yaw on one leg only, and a turning gait on legs without hip yaws, are
/// refused naming the field.
#[test]
fn five_joint_legs_need_both_and_a_gait_that_does_not_turn() {
    let (ron, _) = common::five_joint_op3();
    let one_sided = ron.replace(
        "        (name: \"r_hip_roll\"",
        "        (name: \"r_hip_yaw\", role: RightLeg(HipYaw)),\n        (name: \"r_hip_roll\"",
    );
    assert_ne!(one_sided, ron);
    let e = JuppDescription::parse(&one_sided, "five.ron")
        .expect_err("refused")
        .to_string();
    assert!(
        e.contains("five.ron")
            && e.contains("field `joints`")
            && e.contains("hip yaw is given for the right leg only"),
        "{e}"
    );
    let turning = ron.replace("step_yaw: 0.0,", "");
    let e = JuppDescription::parse(&turning, "five.ron")
        .expect_err("refused")
        .to_string();
    assert!(
        e.contains("gait.step_yaw") && e.contains("cannot turn"),
        "{e}"
    );
    let turning = ron.replace(
        "max_speed: (0.28, 0.094, 0.0)",
        "max_speed: (0.28, 0.094, 1.0)",
    );
    let e = JuppDescription::parse(&turning, "five.ron")
        .expect_err("refused")
        .to_string();
    assert!(e.contains("gait.max_speed[2]"), "{e}");
}
