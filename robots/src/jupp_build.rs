//! The parts of [`JuppRobot::new`](crate::jupp_robot::JuppRobot::new): the joint
//! indices, the standing pose, the ground, the URDF's bodies, colliders and joints
//! in the physics world, the servos, the push points and the robot's info.
//!
//! Each builder does what `new` did at its place, in the same order: the order in
//! which bodies, colliders and joints go into the world (the rapier handles) is part
//! of the simulation's determinism.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use rapier3d::geometry::MeshConverter;
use rapier3d::prelude::*;
use rapier3d_urdf::urdf_rs;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot, UrdfRobotHandles};
use upright_core::{RobotInfo, SoleGeometry};

use crate::error::RobotBuildError;
use crate::gait_engine::{GaitOutput, StepGeometry};
use crate::jupp_description::{ArmJoint, JointRole, JuppDescription, LegJoint};
use crate::jupp_robot::{JuppOptions, Part};
use crate::kinematics::{JuppKinematics, KinematicTree};
use crate::leg_ik::{LegKinematics, axis_sense};
use crate::physics_world::PhysicsWorld3;
use crate::servo::{ServoSpec, ServoState};

/// The handles of the URDF robot inserted with multibody joints.
pub(crate) type UrdfHandles = UrdfRobotHandles<Option<MultibodyJointHandle>>;

/// A push point: tree link index, point in the link frame, unit direction.
pub(crate) type PushPoint = (usize, Point3<f64>, Vector3<f64>);

/// The error for the URDF file `urdf_file` with message `m`.
fn urdf_err(urdf_file: &str, m: String) -> RobotBuildError {
    RobotBuildError::Urdf {
        file: urdf_file.to_string(),
        message: m,
    }
}

/// How each joint is driven: the readings-order index of each leg joint, of each
/// arm joint the robot has with the sense of its URDF axis, of the trunk joint if
/// any, and the joints that hold their rest angle.
#[derive(Clone, Debug)]
pub(crate) struct JointMap {
    /// Leg joints `[left, right][hip yaw, hip roll, hip pitch, knee, ankle pitch,
    /// ankle roll]`; the hip yaws `None` for five-joint legs.
    pub(crate) leg: [[Option<usize>; 6]; 2],
    /// Arm joints `[left, right][shoulder pitch, shoulder roll, elbow]`, where the
    /// robot has them.
    pub(crate) arm: [[Option<Drive>; 3]; 2],
    /// The trunk joint, if the robot has one.
    pub(crate) trunk: Option<Drive>,
    /// Joints that hold their rest angle: index and angle, rad.
    pub(crate) hold: Vec<(usize, f64)>,
}

/// One joint the gait's angle drives: `goal = ±angle + rest`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Drive {
    /// Readings-order index.
    pub(crate) index: usize,
    /// Whether the URDF axis points against the gait's (−x or −y), so the angle is
    /// negated.
    pub(crate) flip: bool,
    /// [`crate::jupp_description::JointSpec::rest`], rad.
    pub(crate) rest: f64,
}

impl Drive {
    /// The goal for the gait's angle `a`, rad (exactly `a` for an unflipped joint
    /// without rest angle).
    fn goal(&self, a: f64) -> f64 {
        let a = if self.flip { -a } else { a };
        if self.rest != 0.0 { a + self.rest } else { a }
    }
}

/// The gait's axis of each arm joint in the trunk frame at the zero pose.
const ARM_AXES: [Vector3<f64>; 3] = [
    Vector3::new(0.0, 1.0, 0.0),
    Vector3::new(1.0, 0.0, 0.0),
    Vector3::new(0.0, 1.0, 0.0),
];

impl JointMap {
    /// The joints of `desc` by role, with the sense of each arm and trunk joint
    /// read from `tree` (the URDF `file`).
    ///
    /// # Errors
    /// A missing leg role, or an arm or trunk joint whose axis, at the zero pose,
    /// is not along the gait's (naming the joint and the file).
    pub(crate) fn new(
        desc: &JuppDescription,
        tree: &KinematicTree,
        file: &str,
    ) -> Result<Self, RobotBuildError> {
        let idx = |role: JointRole| {
            desc.joint_index(role).ok_or_else(|| {
                RobotBuildError::field(
                    desc.source_name(),
                    "joints",
                    format!("no joint with role {role:?}"),
                )
            })
        };
        let mut zero = Vec::new();
        tree.link_poses(&vec![0.0; desc.joints.len()], &mut zero);
        let drive =
            |role: JointRole, axis: Vector3<f64>| -> Result<Option<Drive>, RobotBuildError> {
                let Some(index) = desc.joint_index(role) else {
                    return Ok(None);
                };
                let link = tree.links.iter().position(|l| l.joint == Some(index));
                let Some(link) = link else {
                    return Err(urdf_err(
                        file,
                        format!("joint `{}` not in the tree", desc.joints[index].name),
                    ));
                };
                let a = zero[link].rotation * tree.links[link].axis.into_inner();
                let Some(flip) = axis_sense(&a, &axis) else {
                    return Err(urdf_err(
                        file,
                        format!(
                            "joint `{}` (role {role:?}) turns about ({:.3}, {:.3}, {:.3}) in the \
                         trunk frame at the zero pose; the gait moves it about ({}, {}, {}) \
                         or the opposite: give it role Hold if the gait should not move it",
                            desc.joints[index].name, a.x, a.y, a.z, axis.x, axis.y, axis.z
                        ),
                    ));
                };
                Ok(Some(Drive {
                    index,
                    flip,
                    rest: desc.joints[index].rest,
                }))
            };
        let mut leg = [[None; 6]; 2];
        let mut arm = [[None; 3]; 2];
        for (k, j) in LegJoint::ALL.into_iter().enumerate() {
            let (l, r) = (JointRole::LeftLeg(j), JointRole::RightLeg(j));
            if j == LegJoint::HipYaw {
                // Optional (five-joint legs); the description checks both or neither.
                leg[0][k] = desc.joint_index(l);
                leg[1][k] = desc.joint_index(r);
            } else {
                leg[0][k] = Some(idx(l)?);
                leg[1][k] = Some(idx(r)?);
            }
        }
        for k in 0..3 {
            arm[0][k] = drive(JointRole::LeftArm(ArmJoint::ALL[k]), ARM_AXES[k])?;
            arm[1][k] = drive(JointRole::RightArm(ArmJoint::ALL[k]), ARM_AXES[k])?;
        }
        let trunk = drive(JointRole::TrunkPitch, Vector3::y())?;
        let hold = desc
            .joints
            .iter()
            .enumerate()
            .filter(|(_, j)| j.role == JointRole::Hold)
            .map(|(i, j)| (i, j.rest))
            .collect();
        Ok(Self {
            leg,
            arm,
            trunk,
            hold,
        })
    }

    /// Writes the joint goals (readings order) of the gait posture `out` to `goals`.
    pub(crate) fn write_goals(&self, legs: &LegKinematics, out: &GaitOutput, goals: &mut [f64]) {
        // Without a trunk joint the pelvis is the trunk: the gait's trunk angle is
        // not the legs' to make up.
        let trunk = if self.trunk.is_some() {
            out.trunk_joint
        } else {
            0.0
        };
        for side in 0..2 {
            let q = legs.leg_joints(side, &out.legs[side], out.lean, trunk);
            for (k, i) in self.leg[side].iter().enumerate() {
                if let Some(i) = *i {
                    goals[i] = q[k];
                }
            }
            for k in 0..3 {
                if let Some(d) = self.arm[side][k] {
                    goals[d.index] = d.goal(out.arms[side][k]);
                }
            }
        }
        if let Some(d) = self.trunk {
            goals[d.index] = d.goal(out.trunk_joint);
        }
        for &(i, rest) in &self.hold {
            goals[i] = rest;
        }
    }
}

/// The leg geometry the gait places targeted steps with: hip–ankle length and the hip
/// points' lateral positions in the pelvis frame.
pub(crate) fn step_geometry(legs: &LegKinematics) -> StepGeometry {
    StepGeometry {
        leg_length: 0.5 * (legs.legs[0].length() + legs.legs[1].length()),
        hip_y: [legs.legs[0].hip.y, legs.legs[1].hip.y],
    }
}

/// The trunk height that puts the soles on the ground (the lowest sole corner
/// 0.5 mm above it) with the links at `poses` and the trunk rotated by `trunk_rot`.
pub(crate) fn stand_height(
    tree: &KinematicTree,
    desc: &JuppDescription,
    poses: &[Isometry3<f64>],
    trunk_rot: UnitQuaternion<f64>,
) -> f64 {
    let (sl, sw) = desc.sole_size;
    let mut min_z = f64::INFINITY;
    for (f, offset) in tree.feet.iter().zip(&tree.sole_offset) {
        let sole = poses[*f] * offset;
        for (x, y) in [
            (sl / 2.0, sw / 2.0),
            (-sl / 2.0, sw / 2.0),
            (sl / 2.0, -sw / 2.0),
            (-sl / 2.0, -sw / 2.0),
        ] {
            let p = trunk_rot * (sole * Point3::new(x, y, 0.0));
            min_z = min_z.min(p.z);
        }
    }
    -min_z + 0.0005
}

/// Checks `ground_half` (half the ground tile's side, m) and inserts the fixed
/// ground body and its collider with friction `mu`; returns their handles.
pub(crate) fn insert_ground(
    world: &mut PhysicsWorld3,
    ground_half: f64,
    mu: Real,
) -> Result<(RigidBodyHandle, ColliderHandle), RobotBuildError> {
    if !(ground_half.is_finite() && ground_half >= 1.0) {
        return Err(RobotBuildError::field(
            "JuppOptions",
            "ground_half_size",
            format!("must be a number of at least 1 m, got {ground_half}"),
        ));
    }
    let ground_body = world.bodies.insert(RigidBodyBuilder::fixed());
    let ground = world.colliders.insert_with_parent(
        ColliderBuilder::cuboid(ground_half as Real, ground_half as Real, 0.5)
            .translation(Vector::new(0.0, 0.0, -0.5))
            .friction(mu),
        ground_body,
        &mut world.bodies,
    );
    Ok((ground_body, ground))
}

/// Inserts the URDF robot's bodies, colliders (friction `mu`) and multibody joints,
/// the trunk at height `stand_height` pitched by `lean`; returns their handles.
pub(crate) fn insert_urdf(
    world: &mut PhysicsWorld3,
    urdf: &urdf_rs::Robot,
    stand_height: f64,
    lean: f64,
    mu: Real,
) -> UrdfHandles {
    let shift = Pose::from_parts(
        Vector::new(0.0, 0.0, stand_height as Real),
        Rotation::from_rotation_y(lean as Real),
    );
    let options = UrdfLoaderOptions {
        squeeze_empty_fixed_links: false,
        enable_joint_collisions: false,
        shift,
        collider_blueprint: ColliderBuilder::default().density(0.0).friction(mu),
        // A collision mesh is simulated as its convex hull: a triangle mesh has no
        // inside for the contact solver, and a link's collision shape is meant to
        // be its outline (meshes are resolved to paths by `urdf_prepare::prepare`).
        mesh_converter: Some(MeshConverter::ConvexHull),
        ..UrdfLoaderOptions::default()
    };
    let urdf_robot = UrdfRobot::from_robot(urdf, options, std::path::Path::new("."));
    urdf_robot.insert_using_multibody_joints(
        &mut world.bodies,
        &mut world.colliders,
        &mut world.multibody_joints,
        UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
    )
}

/// The body handle of the URDF link named `name`.
fn body_of(
    urdf: &urdf_rs::Robot,
    handles: &UrdfHandles,
    urdf_file: &str,
    name: &str,
) -> Result<RigidBodyHandle, RobotBuildError> {
    let i = urdf
        .links
        .iter()
        .position(|l| l.name == name)
        .ok_or_else(|| urdf_err(urdf_file, format!("link `{name}` not found")))?;
    Ok(handles.links[i].body)
}

/// The body handle of each link of `tree` (tree order), every one set never to
/// sleep.
pub(crate) fn link_bodies(
    world: &mut PhysicsWorld3,
    tree: &KinematicTree,
    urdf: &urdf_rs::Robot,
    handles: &UrdfHandles,
    urdf_file: &str,
) -> Result<Vec<RigidBodyHandle>, RobotBuildError> {
    // URDF link index → body handle; tree links by name.
    let link_bodies = tree
        .links
        .iter()
        .map(|l| body_of(urdf, handles, urdf_file, &l.name))
        .collect::<Result<Vec<_>, _>>()?;
    // Every collision shape of the URDF became a collider (a mesh file the loader
    // cannot read would leave its link without one, silently).
    for (l, &h) in tree.links.iter().zip(&link_bodies) {
        let want = urdf
            .links
            .iter()
            .find(|u| u.name == l.name)
            .map_or(0, |u| u.collision.len());
        let got = world.bodies.get(h).map_or(0, |b| b.colliders().len());
        if got < want {
            return Err(urdf_err(
                urdf_file,
                format!(
                    "link `{}`: {want} collision shapes in the file, {got} loaded (a mesh \
                     that is not a readable STL file?)",
                    l.name
                ),
            ));
        }
    }
    // A robot never sleeps: rapier would put a still (standing, crouched) robot's
    // bodies to sleep, and changed motor targets do not wake them, so the robot
    // would freeze in place when the gait resumes.
    for &h in &link_bodies {
        if let Some(b) = world.bodies.get_mut(h) {
            *b.activation_mut() = RigidBodyActivation::cannot_sleep();
        }
    }
    Ok(link_bodies)
}

/// The sole colliders `[left, right]`: the first collider of each foot body.
pub(crate) fn sole_colliders(
    world: &PhysicsWorld3,
    foot_bodies: [RigidBodyHandle; 2],
    desc: &JuppDescription,
    urdf_file: &str,
) -> Result<[ColliderHandle; 2], RobotBuildError> {
    let first_collider = |b: RigidBodyHandle, what: &str| {
        world
            .bodies
            .get(b)
            .and_then(|rb| rb.colliders().first().copied())
            .ok_or_else(|| urdf_err(urdf_file, format!("{what} has no collision shape")))
    };
    Ok([
        first_collider(foot_bodies[0], &desc.feet.0)?,
        first_collider(foot_bodies[1], &desc.feet.1)?,
    ])
}

/// Every collider of the robot with the part it belongs to (sole, limb, or a part
/// whose ground contact is a fall), and the colliders of the left `[0]` and right
/// `[1]` leg.
pub(crate) fn collider_parts(
    world: &PhysicsWorld3,
    tree: &KinematicTree,
    link_bodies: &[RigidBodyHandle],
) -> (Vec<(ColliderHandle, Part)>, [Vec<ColliderHandle>; 2]) {
    let mut parts = Vec::new();
    let mut leg_colliders: [Vec<ColliderHandle>; 2] = [Vec::new(), Vec::new()];
    for (i, &body) in link_bodies.iter().enumerate() {
        // The legs' colliders, for measuring how close the legs come to each
        // other (the robot does not simulate leg-to-leg contact: see
        // `legs_distance`).
        if let Some(side) = leg_side(tree, i)
            && let Some(rb) = world.bodies.get(body)
        {
            leg_colliders[side].extend(rb.colliders().iter().copied());
        }
        // The legs' links touch the ground in a stumble; the trunk, pelvis, arms and
        // head touching it is a fall.
        let kind = if tree.feet.contains(&i) {
            Part::Sole
        } else if leg_side(tree, i).is_none() {
            Part::Fall
        } else {
            Part::Limb
        };
        if let Some(rb) = world.bodies.get(body) {
            for (k, c) in rb.colliders().iter().enumerate() {
                let kind = if kind == Part::Sole && k > 0 {
                    Part::Limb
                } else {
                    kind
                };
                parts.push((*c, kind));
            }
        }
    }
    (parts, leg_colliders)
}

/// The leg (0 left, 1 right) link `i` of `tree` belongs to: a link on the chain
/// from the trunk to one foot but not the other's (so the pelvis and trunk belong to
/// neither), or a link below a foot; `None` for every other link.
fn leg_side(tree: &KinematicTree, i: usize) -> Option<usize> {
    let chain = |mut k: usize| {
        let mut v = vec![k];
        while let Some(p) = tree.links[k].parent {
            v.push(p);
            k = p;
        }
        v
    };
    let feet = [chain(tree.feet[0]), chain(tree.feet[1])];
    for side in 0..2 {
        if feet[side].contains(&i) && !feet[1 - side].contains(&i) {
            return Some(side);
        }
    }
    let up = chain(i);
    (0..2).find(|&side| up.contains(&tree.feet[side]))
}

/// The multibody the trunk body `trunk_body` belongs to.
pub(crate) fn trunk_multibody(
    world: &PhysicsWorld3,
    trunk_body: RigidBodyHandle,
    urdf_file: &str,
) -> Result<MultibodyIndex, RobotBuildError> {
    world
        .multibody_joints
        .rigid_body_link(trunk_body)
        .map(|l| l.multibody)
        .ok_or_else(|| urdf_err(urdf_file, "the trunk is not part of a multibody".into()))
}

/// The multibody link id of each joint of `desc` (readings order).
pub(crate) fn joint_links(
    world: &PhysicsWorld3,
    desc: &JuppDescription,
    urdf: &urdf_rs::Robot,
    handles: &UrdfHandles,
    urdf_file: &str,
) -> Result<Vec<usize>, RobotBuildError> {
    // Multibody link id of each joint.
    let mut joint_links = Vec::with_capacity(desc.joints.len());
    for (i, j) in desc.joints.iter().enumerate() {
        let child = &urdf
            .joints
            .iter()
            .find(|u| u.name == j.name)
            .ok_or_else(|| {
                urdf_err(
                    urdf_file,
                    format!("joint `{}` (joints[{i}]) not found", j.name),
                )
            })?
            .child
            .link;
        let b = body_of(urdf, handles, urdf_file, child)?;
        let link = world.multibody_joints.rigid_body_link(b).ok_or_else(|| {
            urdf_err(
                urdf_file,
                format!("joint `{}` is not a multibody joint", j.name),
            )
        })?;
        joint_links.push(link.id);
    }
    Ok(joint_links)
}

/// Every joint's passive dynamics: viscous damping (N·m·s/rad), reflected rotor
/// inertia (kg·m²) and dry friction (N·m), from the description.
#[derive(Clone, Copy, Debug)]
pub(crate) struct JointPassive {
    pub(crate) damping: f64,
    pub(crate) armature: f64,
    pub(crate) friction: f64,
}

/// Puts the multibody `mb` at the joint angles `goals` (readings order, joint `i` at
/// link `joint_links[i]`) with the description's passive joint dynamics and the servos'
/// motors (`specs`, at physics step `physics_dt`) holding them, and moves its bodies
/// there.
#[allow(clippy::too_many_arguments)]
pub(crate) fn pose_multibody(
    world: &mut PhysicsWorld3,
    mb: MultibodyIndex,
    joint_links: &[usize],
    goals: &[f64],
    specs: &[ServoSpec],
    passive: JointPassive,
    physics_dt: f64,
    urdf_file: &str,
) -> Result<(), RobotBuildError> {
    let mbody = world
        .multibody_joints
        .get_multibody_mut(mb)
        .ok_or_else(|| urdf_err(urdf_file, "multibody missing".into()))?;
    // Initial joint angles.
    let mut disp: Vec<Real> = vec![0.0; mbody.ndofs()];
    for (i, &l) in joint_links.iter().enumerate() {
        if let Some(link) = mbody.link(l) {
            disp[link.assembly_id()] = goals[i] as Real;
        }
    }
    mbody.apply_displacements(&disp);
    // No default damping: the root is free, the joints have the servo's.
    mbody.damping_mut().fill(0.0);
    for &l in joint_links {
        if let Some(link) = mbody.link(l) {
            let k = link.assembly_id();
            mbody.damping_mut()[k] = passive.damping as Real;
            // Zero by default: set only when given, so a robot without them is
            // simulated as before.
            if passive.armature != 0.0 {
                mbody.armature_mut()[k] = passive.armature as Real;
            }
            if passive.friction != 0.0 {
                mbody.frictions_mut()[k] = passive.friction as Real;
            }
        }
    }
    set_servo_motors(mbody, joint_links, goals, specs, physics_dt);
    mbody.forward_kinematics(&world.bodies, true);
    mbody.update_rigid_bodies(&mut world.bodies, true);
    Ok(())
}

/// Sets each joint's motor to the servo's PD law (`specs`, at physics step
/// `physics_dt`) towards its goal in `goals`.
fn set_servo_motors(
    mbody: &mut Multibody,
    joint_links: &[usize],
    goals: &[f64],
    specs: &[ServoSpec],
    physics_dt: f64,
) {
    for (i, &l) in joint_links.iter().enumerate() {
        if let Some(link) = mbody.link_mut(l) {
            let s = &specs[i];
            let d = &mut link.joint.data;
            d.set_motor_model(JointAxis::AngX, MotorModel::ForceBased);
            d.set_motor(
                JointAxis::AngX,
                goals[i] as Real,
                0.0,
                s.stiffness as Real,
                s.motor_damping(physics_dt) as Real,
            );
            d.set_motor_max_force(JointAxis::AngX, s.max_torque as Real);
        }
    }
}

/// The description's push points, each as its tree link, point in the link frame
/// and unit direction.
pub(crate) fn push_points(
    desc: &JuppDescription,
    tree: &KinematicTree,
) -> Result<Vec<PushPoint>, RobotBuildError> {
    let mut push_points = Vec::new();
    for (i, p) in desc.push_points.iter().enumerate() {
        let link = tree.link_index(&p.link).ok_or_else(|| {
            RobotBuildError::field(
                desc.source_name(),
                format!("push_points[{i}].link"),
                format!("link `{}` is not a link of the URDF", p.link),
            )
        })?;
        let d = Vector3::new(p.direction.0, p.direction.1, p.direction.2).normalize();
        push_points.push((link, Point3::new(p.point.0, p.point.1, p.point.2), d));
    }
    Ok(push_points)
}

/// The robot's [`RobotInfo`], with the standing centre-of-mass height from the link
/// poses `poses`, the trunk at `stand_height` rotated by `trunk_rot`.
pub(crate) fn robot_info(
    name: &str,
    desc: &JuppDescription,
    opts: &JuppOptions,
    tree: &KinematicTree,
    poses: &[Isometry3<f64>],
    stand_height: f64,
    trunk_rot: UnitQuaternion<f64>,
) -> RobotInfo {
    let (hx, hy) = desc.sole_size;
    let kin = JuppKinematics::new(tree.clone());
    let com0 = {
        let c = tree.com_from_poses(poses);
        stand_height + (trunk_rot * c).z
    };
    RobotInfo {
        name: name.into(),
        model_key: desc.model_key.clone(),
        joint_names: desc.joints.iter().map(|j| j.name.clone()).collect(),
        push_points: desc.push_points.iter().map(|p| p.name.clone()).collect(),
        has_foot_forces: opts.foot_sensors,
        sole: Some(SoleGeometry {
            length: hx,
            width: hy,
        }),
        kinematics: Some(Arc::new(kin)),
        max_speed: desc.gait.max_speed,
        gait_frequency: desc.gait.frequency_hz,
        com_height: com0,
        stepping: desc.gait.step_limits(),
        protective: None,
        imu: Some(upright_core::ImuInfo {
            accel_range: desc.imu.accel.range,
            gyro_range: desc.imu.gyro.range,
        }),
    }
}

/// The servos' states, each at rest at its goal in `goals`.
pub(crate) fn servo_states(goals: &[f64]) -> Vec<ServoState> {
    goals
        .iter()
        .map(|&g| ServoState {
            setpoint: g,
            setpoint_vel: 0.0,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::jupp_description::{JUPP_RON, JUPP_URDF, parse_urdf};

    #[test]
    fn push_point_on_an_unknown_link_names_the_description_file() {
        let mut desc = JuppDescription::parse(JUPP_RON, "my.ron").expect("ron");
        let urdf = parse_urdf(JUPP_URDF, "x.urdf").expect("urdf");
        let tree = KinematicTree::new(&urdf, &desc, "x.urdf").expect("tree");
        assert_eq!(
            push_points(&desc, &tree).expect("shipped").len(),
            desc.push_points.len()
        );
        desc.push_points[1].link = "nose".into();
        let e = push_points(&desc, &tree).expect_err("unknown link");
        assert_eq!(
            e.to_string(),
            "my.ron: field `push_points[1].link`: link `nose` is not a link of the URDF"
        );
    }

    #[test]
    fn a_missing_joint_role_names_the_description_file() {
        let desc = JuppDescription::parse(JUPP_RON, "my.ron").expect("ron");
        let urdf = crate::jupp_description::parse_urdf(JUPP_URDF, "x.urdf").expect("urdf");
        let tree = KinematicTree::new(&urdf, &desc, "x.urdf").expect("tree");
        let mut desc = desc;
        desc.joints
            .retain(|j| j.role != JointRole::RightLeg(LegJoint::Knee));
        let e = JointMap::new(&desc, &tree, "x.urdf").expect_err("no knee");
        assert_eq!(
            e.to_string(),
            "my.ron: field `joints`: no joint with role RightLeg(Knee)"
        );
    }

    #[test]
    fn the_shipped_arms_and_trunk_turn_the_gaits_way_and_an_arm_about_z_is_refused() {
        let desc = JuppDescription::parse(JUPP_RON, "my.ron").expect("ron");
        let urdf = crate::jupp_description::parse_urdf(JUPP_URDF, "x.urdf").expect("urdf");
        let tree = KinematicTree::new(&urdf, &desc, "x.urdf").expect("tree");
        let map = JointMap::new(&desc, &tree, "x.urdf").expect("map");
        for d in map.arm.iter().flatten().chain([&map.trunk]) {
            let d = d.expect("Jupp has every arm joint and a trunk joint");
            assert!(!d.flip && d.rest == 0.0);
            assert_eq!(d.goal(-0.0_f64).to_bits(), (-0.0_f64).to_bits());
        }
        assert!(map.hold.is_empty());
        let turned = JUPP_URDF.replacen(r#"<axis xyz="0 1 0"/>"#, r#"<axis xyz="0 -1 0"/>"#, 1);
        let urdf = crate::jupp_description::parse_urdf(&turned, "x.urdf").expect("urdf");
        let tree = KinematicTree::new(&urdf, &desc, "x.urdf").expect("tree");
        let map = JointMap::new(&desc, &tree, "x.urdf").expect("flipped trunk");
        assert!(map.trunk.expect("trunk").flip);
        assert_eq!(map.trunk.expect("trunk").goal(0.25), -0.25);
        let elbow = desc
            .joints
            .iter()
            .position(|j| j.role == JointRole::LeftArm(ArmJoint::Elbow))
            .expect("elbow");
        let name = &desc.joints[elbow].name;
        let at = JUPP_URDF
            .find(&format!("<joint name=\"{name}\""))
            .expect("elbow joint");
        let axis = at + JUPP_URDF[at..].find("<axis").expect("axis");
        let end = axis + JUPP_URDF[axis..].find("/>").expect("end") + 2;
        let sideways = format!(
            "{}<axis xyz=\"0 0 1\"/>{}",
            &JUPP_URDF[..axis],
            &JUPP_URDF[end..]
        );
        let urdf = crate::jupp_description::parse_urdf(&sideways, "x.urdf").expect("urdf");
        let tree = KinematicTree::new(&urdf, &desc, "x.urdf").expect("tree");
        let e = JointMap::new(&desc, &tree, "x.urdf").expect_err("elbow about z");
        assert!(
            e.to_string().contains(&format!(
                "joint `{name}` (role LeftArm(Elbow)) turns about (0.000, 0.000, 1.000)"
            )),
            "{e}"
        );
    }
}
