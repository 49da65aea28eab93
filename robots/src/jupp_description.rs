//! The robot description: the URDF (body, joints, masses, shapes) plus the RON file of
//! what the framework needs (joint roles, servo gains, IMU mount, push points, gait and
//! sensor parameters). Both default files are embedded, so the default robot needs no
//! file at run time.

use std::path::Path;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use upright_core::config::check;
use upright_core::{FieldError, Validate};

use crate::error::RobotBuildError;
use crate::gait_engine::GaitParams;
use crate::imu_model::ImuParams;
use crate::servo::ServoSpec;

/// The default URDF, embedded.
pub const JUPP_URDF: &str = include_str!("../data/jupp.urdf");
/// The default RON description, embedded.
pub const JUPP_RON: &str = include_str!("../data/jupp.ron");
/// The OP3's URDF, embedded.
pub const OP3_URDF: &str = include_str!("../data/op3.urdf");
/// The OP3's RON description, embedded.
pub const OP3_RON: &str = include_str!("../data/op3.ron");

/// One of the six leg joints, in kinematic order from the hip.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum LegJoint {
    /// Hip yaw, about z.
    HipYaw,
    /// Hip roll, about x.
    HipRoll,
    /// Hip pitch, about y (positive swings the leg backward).
    HipPitch,
    /// Knee, about y (positive bends the knee, shank backward).
    Knee,
    /// Ankle pitch, about y.
    AnklePitch,
    /// Ankle roll, about x.
    AnkleRoll,
}

impl LegJoint {
    /// The six, in kinematic order from the hip (`ALL[j.index()] == j`).
    pub const ALL: [LegJoint; 6] = [
        LegJoint::HipYaw,
        LegJoint::HipRoll,
        LegJoint::HipPitch,
        LegJoint::Knee,
        LegJoint::AnklePitch,
        LegJoint::AnkleRoll,
    ];

    /// Index 0..6 in kinematic order.
    pub fn index(self) -> usize {
        self as usize
    }
}

/// One of the three arm joints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ArmJoint {
    /// Shoulder pitch, about y (positive swings the arm backward).
    ShoulderPitch,
    /// Shoulder roll, about x.
    ShoulderRoll,
    /// Elbow, about y.
    Elbow,
}

impl ArmJoint {
    /// The three (`ALL[j.index()] == j`).
    pub const ALL: [ArmJoint; 3] = [
        ArmJoint::ShoulderPitch,
        ArmJoint::ShoulderRoll,
        ArmJoint::Elbow,
    ];

    /// Index 0..3.
    pub fn index(self) -> usize {
        self as usize
    }
}

/// What a joint does for the gait engine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum JointRole {
    /// A joint of the left leg.
    LeftLeg(LegJoint),
    /// A joint of the right leg.
    RightLeg(LegJoint),
    /// A joint of the left arm.
    LeftArm(ArmJoint),
    /// A joint of the right arm.
    RightArm(ArmJoint),
    /// The trunk joint (pitch between trunk and pelvis; positive bends the trunk forward).
    TrunkPitch,
    /// A joint the gait does not move (a head pan or tilt, a wrist, an elbow that
    /// bends sideways): it holds its [`JointSpec::rest`] angle. Any number of joints
    /// may have it.
    Hold,
}

impl JointRole {
    /// Whether the role belongs to one joint only (every role but [`Self::Hold`]).
    pub fn is_unique(self) -> bool {
        self != Self::Hold
    }
}

/// A joint of the description.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// URDF joint name.
    pub name: String,
    /// Role for the gait engine.
    pub role: JointRole,
    /// Angle added to what the gait asks of an arm, trunk or held joint, rad, in the
    /// URDF joint's own sense (default 0): a robot whose zero pose has the arms
    /// stretched out sideways gives its shoulder roll the angle that brings them
    /// down. Refused for leg joints, whose angles the leg IK sets. In [−π, π].
    #[serde(default)]
    pub rest: f64,
}

/// A named point where a push may act.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PushPointSpec {
    /// Name used by [`upright_core::Push::point`].
    pub name: String,
    /// URDF link the point belongs to.
    pub link: String,
    /// Point in the link frame, m.
    pub point: (f64, f64, f64),
    /// Direction of the force in the link frame (pointing into the body); normalised on
    /// load. At the push onset it is projected onto the ground plane in the world frame
    /// and held fixed there for the push's duration.
    pub direction: (f64, f64, f64),
}

/// The RON part of the description (`data/jupp.ron`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JuppDescription {
    /// Identifies body, gait and IMU for learned attitude models (e.g. `"jupp-v2"`):
    /// change it whenever any of them changes, so that older models are refused.
    pub model_key: String,
    /// Actuated joints, in the order of the readings.
    pub joints: Vec<JointSpec>,
    /// Root link, carrying the IMU; its frame is the trunk frame of the readings.
    pub trunk_link: String,
    /// Left and right foot links; the first collision shape of each is the sole.
    pub feet: (String, String),
    /// Sole frame origin (centre of the sole's bottom face) in the left foot link
    /// frame, m; the right foot's is mirrored (y negated).
    pub sole_offset: (f64, f64, f64),
    /// Sole length (x) and width (y), m.
    pub sole_size: (f64, f64),
    /// Friction coefficient of the soles (and of every other body part), combined with
    /// the ground's by averaging.
    pub sole_friction: f64,
    /// Passive viscous friction of every joint (gearbox), N·m·s/rad, on top of the
    /// servo's damping (default 0; rapier's own default would be 0.1).
    #[serde(default)]
    pub joint_damping: f64,
    /// Reflected rotor inertia of every joint (the servo's motor turning through its
    /// gearbox, MuJoCo's `armature`), kg·m², added to the joint's own inertia
    /// (default 0). A geared servo's rotor can outweigh the small links it turns.
    #[serde(default)]
    pub joint_armature: f64,
    /// Dry friction of every joint (gearbox), the largest torque it resists motion
    /// with, N·m (MuJoCo's `frictionloss`; default 0).
    #[serde(default)]
    pub joint_friction: f64,
    /// Servo of every leg joint and of the trunk joint.
    pub leg_servo: ServoSpec,
    /// Servo of every arm joint and every held joint ([`JointRole::Hold`]).
    pub arm_servo: ServoSpec,
    /// IMU position in the trunk link frame, m.
    pub imu_position: (f64, f64, f64),
    /// IMU orientation in the trunk link frame, roll-pitch-yaw, rad.
    pub imu_rpy: (f64, f64, f64),
    /// Named push points.
    pub push_points: Vec<PushPointSpec>,
    /// Gait parameters (defaults: [`GaitParams::default`]).
    #[serde(default)]
    pub gait: GaitParams,
    /// Trunk IMU noise model (defaults: [`ImuParams::default`]).
    #[serde(default)]
    pub imu: ImuParams,
    /// The file the description was parsed from, as errors name it (set by
    /// [`Self::parse`]; not a field of the RON file). Errors found later, when the
    /// description is matched against its URDF, name this file.
    #[serde(skip)]
    pub source: String,
}

impl JuppDescription {
    /// The servo of a joint with this role: [`Self::arm_servo`] for the arm and held
    /// joints, [`Self::leg_servo`] for the legs and the trunk joint.
    pub fn servo(&self, role: JointRole) -> ServoSpec {
        match role {
            JointRole::LeftArm(_) | JointRole::RightArm(_) | JointRole::Hold => self.arm_servo,
            _ => self.leg_servo,
        }
    }

    /// The file the description came from, for errors: [`Self::source`], or
    /// `robot description` if it is not set.
    pub fn source_name(&self) -> &str {
        if self.source.is_empty() {
            "robot description"
        } else {
            &self.source
        }
    }

    /// Parses a RON description; `file` names it in errors (and becomes
    /// [`Self::source`]).
    ///
    /// # Errors
    /// [`RobotBuildError::Parse`] with line and column, or
    /// [`RobotBuildError::FieldValue`] for a value [`Validate::validate`] refuses.
    pub fn parse(text: &str, file: &str) -> Result<Self, RobotBuildError> {
        let mut d: Self = ron::Options::default()
            .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
            .from_str(text)
            .map_err(|e| RobotBuildError::Parse {
                file: file.to_string(),
                line: e.span.start.line,
                col: e.span.start.col,
                message: e.code.to_string(),
            })?;
        d.source = file.to_string();
        d.validate()
            .map_err(|e| RobotBuildError::from_field(file, e))?;
        Ok(d)
    }

    /// Reads and parses a RON description file.
    ///
    /// # Errors
    /// [`RobotBuildError::Io`] or the errors of [`Self::parse`].
    pub fn load(path: &Path) -> Result<Self, RobotBuildError> {
        let text = std::fs::read_to_string(path).map_err(|source| RobotBuildError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, &path.display().to_string())
    }

    /// The sole frame origins `[left, right]` in their foot link frames, m:
    /// [`Self::sole_offset`] and its mirror in y (a zero y stays +0.0, so a centred
    /// sole is the same bits on both feet).
    pub fn sole_offsets(&self) -> [(f64, f64, f64); 2] {
        let (x, y, z) = self.sole_offset;
        [(x, y, z), (x, if y == 0.0 { y } else { -y }, z)]
    }

    /// Whether the legs have hip yaw joints (six-joint legs); a validated
    /// description gives them for both legs or for neither.
    pub fn has_hip_yaws(&self) -> bool {
        self.joint_index(JointRole::LeftLeg(LegJoint::HipYaw))
            .is_some()
    }

    /// Index of the joint with `role` in the readings order.
    pub fn joint_index(&self, role: JointRole) -> Option<usize> {
        self.joints.iter().position(|j| j.role == role)
    }

    /// IMU pose in the trunk link frame.
    pub fn imu_pose(&self) -> Isometry3<f64> {
        let (x, y, z) = self.imu_position;
        let (r, p, w) = self.imu_rpy;
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(r, p, w),
        )
    }
}

/// The roles every description must give, 10: five per leg, hip roll to ankle roll
/// (the gait's leg IK needs them all). The hip yaws are optional, both or neither (a
/// robot without them cannot turn); arm joints and the trunk joint are optional.
fn required_roles() -> impl Iterator<Item = JointRole> {
    LegJoint::ALL
        .into_iter()
        .filter(|&j| j != LegJoint::HipYaw)
        .flat_map(|j| [JointRole::LeftLeg(j), JointRole::RightLeg(j)])
}

impl Validate for JuppDescription {
    /// Checks the sole, friction and damping values, the joint roles (each once, all
    /// 19), the push directions, the servos, the gait and the IMU; field paths are
    /// those of the RON file (`gait.stop.max_step_y`).
    fn validate(&self) -> Result<(), FieldError> {
        check::positive("sole_size.0", self.sole_size.0)?;
        check::positive("sole_size.1", self.sole_size.1)?;
        check::non_negative("sole_friction", self.sole_friction)?;
        check::non_negative("joint_damping", self.joint_damping)?;
        check::non_negative("joint_armature", self.joint_armature)?;
        check::non_negative("joint_friction", self.joint_friction)?;
        self.leg_servo
            .validate()
            .map_err(|e| e.within("leg_servo"))?;
        self.arm_servo
            .validate()
            .map_err(|e| e.within("arm_servo"))?;
        let mut seen = std::collections::HashMap::new();
        for (i, j) in self.joints.iter().enumerate() {
            let leg = matches!(j.role, JointRole::LeftLeg(_) | JointRole::RightLeg(_));
            if leg && j.rest != 0.0 {
                return Err(FieldError::new(
                    format!("joints[{i}].rest"),
                    j.rest,
                    "a leg joint's angle is the leg IK's; give the rest angle only to \
                     arm, trunk and held joints",
                ));
            }
            check::in_range(
                &format!("joints[{i}].rest"),
                j.rest,
                -std::f64::consts::PI,
                std::f64::consts::PI,
            )?;
            if !j.role.is_unique() {
                continue;
            }
            if let Some(first) = seen.insert(j.role, i) {
                return Err(FieldError::new(
                    format!("joints[{i}].role"),
                    j.role,
                    format!("given twice: already the role of joints[{first}]"),
                ));
            }
        }
        let missing: Vec<String> = required_roles()
            .filter(|r| !seen.contains_key(r))
            .map(|r| format!("{r:?}"))
            .collect();
        if !missing.is_empty() {
            return Err(FieldError {
                field: "joints".into(),
                value: format!("{} roles", seen.len()),
                reason: format!(
                    "needs hip roll, hip pitch, knee, ankle pitch and ankle roll of each \
                     leg, and the hip yaw of both legs or of neither (the gait's leg IK); \
                     missing: {}",
                    missing.join(", ")
                ),
            });
        }
        let yaws = [
            JointRole::LeftLeg(LegJoint::HipYaw),
            JointRole::RightLeg(LegJoint::HipYaw),
        ]
        .map(|r| seen.contains_key(&r));
        if yaws[0] != yaws[1] {
            return Err(FieldError {
                field: "joints".into(),
                value: format!("{} roles", seen.len()),
                reason: format!(
                    "the hip yaw is given for the {} leg only: give it for both legs or, \
                     for five-joint legs, for neither",
                    if yaws[0] { "left" } else { "right" }
                ),
            });
        }
        if !yaws[0] {
            // Without hip yaws the feet cannot turn (the IK takes the leg yaw as 0): a
            // gait that turns, or a turning rate the robot reports, would be a claim
            // the legs do not keep.
            for (field, v) in [
                ("gait.step_yaw", self.gait.step_yaw),
                ("gait.max_speed[2]", self.gait.max_speed[2]),
            ] {
                if v != 0.0 {
                    return Err(FieldError::new(
                        field,
                        v,
                        "must be 0 for legs without a hip yaw joint (the robot cannot turn)",
                    ));
                }
            }
        }
        // Names are the keys a `Push` picks a point by: one given twice would leave
        // the second unreachable.
        let repeat = check::first_repeat(&self.push_points, |p| &p.name);
        for (i, p) in self.push_points.iter().enumerate() {
            if p.name.trim().is_empty() {
                return Err(FieldError::new(
                    format!("push_points[{i}].name"),
                    &p.name,
                    "must not be empty",
                ));
            }
            if let Some((_, first)) = repeat.filter(|&(r, _)| r == i) {
                return Err(FieldError::new(
                    format!("push_points[{i}].name"),
                    &p.name,
                    format!("given twice: already the name of push_points[{first}]"),
                ));
            }
            let d = Vector3::new(p.direction.0, p.direction.1, p.direction.2);
            let field = format!("push_points[{i}].direction");
            if !d.iter().all(|v| v.is_finite()) || d.norm() <= 1e-9 {
                return Err(FieldError::new(
                    field,
                    p.direction,
                    "must be a non-zero vector of finite components",
                ));
            }
            // The direction is normalised by its norm on load: a vector of finite
            // components whose norm overflows (components beyond about 1e154) would
            // normalise to the zero vector, a push without force.
            if !d.norm().is_finite() {
                return Err(FieldError::new(
                    field,
                    p.direction,
                    "its length overflows to infinity, so it cannot be normalised; \
                     give a direction of moderate size (e.g. a unit vector)",
                ));
            }
        }
        self.gait.validate().map_err(|e| e.within("gait"))?;
        self.imu.validate().map_err(|e| e.within("imu"))
    }
}

/// Converts a URDF origin to an isometry.
pub fn urdf_pose(p: &rapier3d_urdf::urdf_rs::Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
        UnitQuaternion::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]),
    )
}

/// Deepest nesting of XML elements a URDF file may have. A URDF is a few levels deep
/// (`robot`, `link`, `collision`, `geometry`, `box`); the URDF reader recurses once per
/// level, so a file nested many thousand levels deep would overflow the stack (an
/// abort, not an error): such files are refused before they are parsed.
pub const MAX_URDF_DEPTH: usize = 64;

/// The 1-based line of the first element nested deeper than [`MAX_URDF_DEPTH`], if
/// any (read with quick-xml's event reader, which does not recurse); malformed markup
/// is left to the URDF parser to report.
fn too_deep_at(text: &str) -> Option<usize> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(text);
    let mut depth = 0usize;
    loop {
        let at = reader.buffer_position();
        match reader.read_event() {
            Ok(Event::Start(_)) => {
                depth += 1;
                if depth > MAX_URDF_DEPTH {
                    let at = usize::try_from(at).unwrap_or(text.len()).min(text.len());
                    return Some(text[..at].matches('\n').count() + 1);
                }
            }
            Ok(Event::End(_)) => depth = depth.saturating_sub(1),
            Ok(Event::Eof) | Err(_) => return None,
            Ok(_) => {}
        }
    }
}

/// Parses URDF text; `file` names it in errors.
///
/// # Errors
/// [`RobotBuildError::Urdf`], also for elements nested deeper than [`MAX_URDF_DEPTH`], for
/// a joint whose parent or child is not a link of the file, and for numbers the
/// physics would not survive (see `check_urdf_numbers`).
pub fn parse_urdf(
    text: &str,
    file: &str,
) -> Result<rapier3d_urdf::urdf_rs::Robot, RobotBuildError> {
    let err = |message: String| RobotBuildError::Urdf {
        file: file.to_string(),
        message,
    };
    if let Some(line) = too_deep_at(text) {
        return Err(err(format!(
            "line {line}: elements nested more than {MAX_URDF_DEPTH} levels deep; \
             a URDF needs a few"
        )));
    }
    let robot = rapier3d_urdf::urdf_rs::read_from_string(text).map_err(|e| err(e.to_string()))?;
    let links: std::collections::HashSet<&str> =
        robot.links.iter().map(|l| l.name.as_str()).collect();
    for j in &robot.joints {
        for (end, link) in [("parent", &j.parent.link), ("child", &j.child.link)] {
            if !links.contains(link.as_str()) {
                return Err(err(format!(
                    "joint `{}`: its {end} link `{link}` is not a link of the file",
                    j.name
                )));
            }
        }
    }
    check_urdf_numbers(&robot).map_err(err)?;
    Ok(robot)
}

/// Largest length a URDF may give, m (joint and shape origins, shape sizes): the
/// simulated ground is 100 m across, and the physics, which runs in `f32`, panics in
/// its contact queries on shapes of 1e23 m.
pub const MAX_URDF_LENGTH_M: f64 = 100.0;
/// Largest link mass (kg) and inertia entry (kg·m²) a URDF may give.
pub const MAX_URDF_MASS: f64 = 1e4;
/// Largest joint limit (rad or m), axis component, effort, speed, damping and friction
/// a URDF may give (so that the physics' `f32` arithmetic on them stays finite).
pub const MAX_URDF_JOINT_VALUE: f64 = 1e6;

/// Checks the numbers of a parsed URDF that the physics takes: every one finite and
/// within the bounds above, shapes of positive size, masses not negative, and the
/// limits of each revolute or prismatic joint in order (the physics clamps the joint's
/// speed between them, and panics on a NaN or on `lower > upper`).
fn check_urdf_numbers(robot: &rapier3d_urdf::urdf_rs::Robot) -> Result<(), String> {
    use rapier3d_urdf::urdf_rs::{Geometry, JointType, Pose};
    const L: f64 = MAX_URDF_LENGTH_M;
    const J: f64 = MAX_URDF_JOINT_VALUE;
    let within = |what: &str, names: &[&str], values: &[f64], lo: f64, hi: f64| match names
        .iter()
        .zip(values)
        .find(|(_, v)| !(v.is_finite() && (lo..=hi).contains(*v)))
    {
        Some((n, v)) => Err(format!("{what} {n} = {v}: must lie in [{lo}, {hi}]")),
        None => Ok(()),
    };
    let positive = |what: &str, names: &[&str], values: &[f64]| {
        within(what, names, values, 0.0, L)?;
        match names.iter().zip(values).find(|(_, v)| **v <= 0.0) {
            Some((n, v)) => Err(format!("{what} {n} = {v}: must be > 0")),
            None => Ok(()),
        }
    };
    let pose = |what: &str, p: &Pose| {
        within(what, &["origin xyz"; 3], &p.xyz[..], -L, L)?;
        within(what, &["origin rpy"; 3], &p.rpy[..], -J, J)
    };
    let geometry = |what: &str, g: &Geometry| match g {
        Geometry::Box { size } => positive(what, &["box size"; 3], &size[..]),
        Geometry::Cylinder { radius, length } => positive(
            what,
            &["cylinder radius", "cylinder length"],
            &[*radius, *length],
        ),
        Geometry::Capsule { radius, length } => {
            positive(what, &["capsule radius"], &[*radius])?;
            within(what, &["capsule length"], &[*length], 0.0, L)
        }
        Geometry::Sphere { radius } => positive(what, &["sphere radius"], &[*radius]),
        Geometry::Mesh { scale, .. } => scale
            .as_ref()
            .map_or(Ok(()), |s| within(what, &["mesh scale"; 3], &s[..], -J, J)),
    };
    for l in &robot.links {
        let what = format!("link `{}`:", l.name);
        let i = &l.inertial;
        pose(&format!("{what} inertial"), &i.origin)?;
        within(&what, &["mass"], &[i.mass.value], 0.0, MAX_URDF_MASS)?;
        let t = &i.inertia;
        within(
            &what,
            &["inertia ixx", "ixy", "ixz", "iyy", "iyz", "izz"],
            &[t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz],
            -MAX_URDF_MASS,
            MAX_URDF_MASS,
        )?;
        for (k, v) in l.visual.iter().enumerate() {
            pose(&format!("{what} visual[{k}]"), &v.origin)?;
            geometry(&format!("{what} visual[{k}]"), &v.geometry)?;
        }
        for (k, c) in l.collision.iter().enumerate() {
            pose(&format!("{what} collision[{k}]"), &c.origin)?;
            geometry(&format!("{what} collision[{k}]"), &c.geometry)?;
        }
    }
    for j in &robot.joints {
        let what = format!("joint `{}`:", j.name);
        pose(&what, &j.origin)?;
        within(&what, &["axis"; 3], &j.axis.xyz[..], -J, J)?;
        let l = &j.limit;
        within(
            &what,
            &["limit lower", "limit upper"],
            &[l.lower, l.upper],
            -J,
            J,
        )?;
        within(
            &what,
            &["limit effort", "limit velocity"],
            &[l.effort, l.velocity],
            0.0,
            J,
        )?;
        if matches!(j.joint_type, JointType::Revolute | JointType::Prismatic) && l.lower > l.upper {
            return Err(format!(
                "{what} limit lower = {} is above limit upper = {}",
                l.lower, l.upper
            ));
        }
        if let Some(d) = &j.dynamics {
            within(
                &what,
                &["damping", "friction"],
                &[d.damping, d.friction],
                0.0,
                J,
            )?;
        }
        if let Some(m) = &j.mimic {
            let values = [m.multiplier.unwrap_or(1.0), m.offset.unwrap_or(0.0)];
            within(&what, &["mimic multiplier", "mimic offset"], &values, -J, J)?;
        }
        if let Some(c) = &j.safety_controller {
            within(
                &what,
                &[
                    "soft_lower_limit",
                    "soft_upper_limit",
                    "k_position",
                    "k_velocity",
                ],
                &[
                    c.soft_lower_limit,
                    c.soft_upper_limit,
                    c.k_position,
                    c.k_velocity,
                ],
                -J,
                J,
            )?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod description_check_tests {
    use super::*;

    /// The shipped description with the first push point's direction replaced.
    fn with_first_direction(direction: &str) -> String {
        let shipped = "(name: \"trunk_front\", link: \"trunk\", point: (0.035, 0.0, 0.03), \
                       direction: (-1.0, 0.0, 0.0))";
        assert!(
            JUPP_RON.contains(shipped),
            "the shipped first push point changed"
        );
        JUPP_RON.replace(
            shipped,
            &format!(
                "(name: \"trunk_front\", link: \"trunk\", point: (0.035, 0.0, 0.03), \
                 direction: {direction})"
            ),
        )
    }

    #[test]
    fn push_direction_whose_norm_overflows_is_refused() {
        for direction in [
            "(1e308, 1e308, 0.0)",
            "(1e200, 0.0, 0.0)",
            "(0.0, 0.0, -1e160)",
        ] {
            let e = JuppDescription::parse(&with_first_direction(direction), "my.ron")
                .expect_err(direction);
            let msg = e.to_string();
            assert!(
                matches!(e, RobotBuildError::FieldValue { .. })
                    && msg.starts_with(&format!(
                        "my.ron: field `push_points[0].direction` = {direction}: "
                    ))
                    && msg.contains("overflows"),
                "{direction}: {msg}"
            );
        }
        // Large but normalisable, and the shipped unit vectors, still load.
        let d = JuppDescription::parse(&with_first_direction("(-1e150, 0.0, 0.0)"), "my.ron")
            .expect("a norm of 1e150 is finite");
        assert_eq!(d.push_points[0].direction, (-1e150, 0.0, 0.0));
        JuppDescription::parse(&with_first_direction("(-1.0, 0.0, 0.0)"), "my.ron")
            .expect("the shipped description");
    }

    #[test]
    fn zero_push_direction_error_names_the_value() {
        let e = JuppDescription::parse(&with_first_direction("(0.0, 0.0, 0.0)"), "my.ron")
            .expect_err("zero direction");
        assert_eq!(
            e.to_string(),
            "my.ron: field `push_points[0].direction` = (0.0, 0.0, 0.0): must be a non-zero vector \
             of finite components"
        );
    }

    fn shipped() -> JuppDescription {
        JuppDescription::parse(JUPP_RON, "my.ron").expect("shipped")
    }

    #[test]
    fn the_shipped_description_is_valid() {
        assert_eq!(shipped().validate(), Ok(()));
    }

    #[test]
    fn a_gait_field_error_names_the_file_the_path_the_value_and_the_rule() {
        let text = JUPP_RON.replacen(
            "shift_blend_s: 0.25,",
            "shift_blend_s: 0.25, max_step_y: 0.05,",
            1,
        );
        assert_ne!(text, JUPP_RON, "the shipped stop parameters changed");
        let e = JuppDescription::parse(&text, "my.ron").expect_err("max_step_y < min_foot_gap");
        assert!(matches!(e, RobotBuildError::FieldValue { .. }), "{e:?}");
        assert_eq!(
            e.to_string(),
            "my.ron: field `gait.stop.max_step_y` = 0.05: must be ≥ stop.min_foot_gap (0.07)"
        );
    }

    #[test]
    fn own_fields_servos_and_imu_are_refused_with_their_path() {
        type Change = fn(&mut JuppDescription);
        let cases: [(Change, &str, &str); 6] = [
            (
                |d| d.sole_size.1 = f64::NAN,
                "sole_size.1",
                "must be a finite number > 0",
            ),
            (
                |d| d.sole_friction = -0.1,
                "sole_friction",
                "must be a finite number ≥ 0",
            ),
            (
                |d| d.joint_damping = f64::INFINITY,
                "joint_damping",
                "must be a finite number ≥ 0",
            ),
            (
                |d| d.leg_servo.stiffness = -1.0,
                "leg_servo.stiffness",
                "must be a finite number > 0",
            ),
            (
                |d| d.arm_servo.max_speed = 0.0,
                "arm_servo.max_speed",
                "must be a finite number > 0",
            ),
            (
                |d| d.imu.gyro.bias = -1.0,
                "imu.gyro.bias",
                "must be a finite number ≥ 0",
            ),
        ];
        for (change, field, reason) in cases {
            let mut d = shipped();
            change(&mut d);
            let e = d.validate().expect_err(field);
            assert_eq!(
                (e.field.as_str(), e.reason.as_str()),
                (field, reason),
                "{e}"
            );
        }
    }

    /// A push point's name is its key: given twice or empty, the description is
    /// refused with the field.
    #[test]
    fn push_point_names_are_unique_and_not_empty() {
        let mut d = JuppDescription::parse(JUPP_RON, "jupp.ron").expect("ron");
        d.validate().expect("shipped description");
        let mut again = d.push_points[2].clone();
        again.point.0 += 0.01;
        d.push_points.push(again);
        let e = d.validate().expect_err("twice").to_string();
        assert!(
            e.contains("push_points[6].name") && e.contains("already the name of push_points[2]"),
            "{e}"
        );
        d.push_points.pop();
        d.push_points[0].name = " ".into();
        let e = d.validate().expect_err("empty").to_string();
        assert!(
            e.contains("push_points[0].name") && e.contains("must not be empty"),
            "{e}"
        );
    }

    #[test]
    fn joint_roles_must_each_be_given_once() {
        let mut d = shipped();
        d.joints[9].role = JointRole::LeftLeg(LegJoint::Knee);
        let e = d.validate().expect_err("twice");
        assert_eq!(
            e.to_string(),
            "field `joints[9].role` = LeftLeg(Knee): given twice: already the role of joints[3]"
        );
        let mut d = shipped();
        d.joints
            .retain(|j| j.role != JointRole::LeftLeg(LegJoint::AnkleRoll));
        let e = d.validate().expect_err("missing");
        assert_eq!(e.field, "joints");
        assert_eq!(e.value, "18 roles");
        assert!(e.reason.ends_with("missing: LeftLeg(AnkleRoll)"), "{e}");
        // The hip yaws are not required (five-joint legs), but both or neither.
        assert_eq!(required_roles().count(), 10);
        let mut d = shipped();
        d.joints
            .retain(|j| j.role != JointRole::RightLeg(LegJoint::HipYaw));
        let e = d.validate().expect_err("one-sided");
        assert_eq!(e.field, "joints");
        assert!(e.reason.contains("for the left leg only"), "{e}");
        d.joints
            .retain(|j| j.role != JointRole::LeftLeg(LegJoint::HipYaw));
        let e = d.validate().expect_err("Jupp's gait turns");
        assert_eq!(e.field, "gait.step_yaw");
        d.gait.step_yaw = 0.0;
        d.gait.max_speed[2] = 0.0;
        assert_eq!(d.validate(), Ok(()));
    }

    #[test]
    fn arms_and_trunk_are_optional_and_held_joints_may_repeat() {
        let mut d = shipped();
        d.joints.retain(|j| {
            !matches!(
                j.role,
                JointRole::LeftArm(_) | JointRole::RightArm(_) | JointRole::TrunkPitch
            )
        });
        for name in ["head_pan", "head_tilt"] {
            d.joints.push(JointSpec {
                name: name.into(),
                role: JointRole::Hold,
                rest: 0.1,
            });
        }
        d.validate().expect("legs and two held joints");
    }

    #[test]
    fn a_rest_angle_is_refused_for_a_leg_joint_and_out_of_range() {
        let mut d = shipped();
        d.joints[3].rest = 0.2;
        let e = d.validate().expect_err("leg rest").to_string();
        assert!(
            e.starts_with("field `joints[3].rest` = 0.2: a leg joint's"),
            "{e}"
        );
        let mut d = shipped();
        let arm = d
            .joints
            .iter()
            .position(|j| j.role == JointRole::LeftArm(ArmJoint::ShoulderRoll))
            .expect("arm");
        d.joints[arm].rest = 4.0;
        let e = d.validate().expect_err("range").to_string();
        assert!(e.contains(&format!("joints[{arm}].rest")), "{e}");
    }

    #[test]
    fn parse_records_the_source_file() {
        let d = JuppDescription::parse(JUPP_RON, "my.ron").expect("shipped");
        assert_eq!(d.source, "my.ron");
        assert_eq!(d.source_name(), "my.ron");
        let unnamed = JuppDescription {
            source: String::new(),
            ..d
        };
        assert_eq!(unnamed.source_name(), "robot description");
        // The source is not a field of the RON file.
        let bad = JUPP_RON.replacen("model_key:", "source: \"x.ron\",\n    model_key:", 1);
        assert!(JuppDescription::parse(&bad, "my.ron").is_err());
    }
}

#[cfg(test)]
mod joint_order_tests {
    use super::*;

    #[test]
    fn all_joints_are_listed_at_their_index() {
        for (k, j) in LegJoint::ALL.iter().enumerate() {
            assert_eq!(j.index(), k);
        }
        for (k, j) in ArmJoint::ALL.iter().enumerate() {
            assert_eq!(j.index(), k);
        }
    }
}
