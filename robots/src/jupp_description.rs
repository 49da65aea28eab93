//! The robot description: the URDF (body, joints, masses, shapes) plus the RON file of
//! what the framework needs (joint roles, servo gains, IMU mount, push points, gait and
//! sensor parameters). Both default files are embedded, so the default robot needs no
//! file at run time.

use std::path::Path;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::RobotsError;
use crate::gait_engine::GaitParams;
use crate::imu_model::ImuParams;
use crate::servo::ServoSpec;

/// The default URDF, embedded.
pub const JUPP_URDF: &str = include_str!("../data/jupp.urdf");
/// The default RON description, embedded.
pub const JUPP_RON: &str = include_str!("../data/jupp.ron");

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
}

/// A joint of the description.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// URDF joint name.
    pub name: String,
    /// Role for the gait engine.
    pub role: JointRole,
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
    /// Sole frame origin (centre of the sole's bottom face) in the foot link frame, m.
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
    /// Servo of every leg joint and of the trunk joint.
    pub leg_servo: ServoSpec,
    /// Servo of every arm joint.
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
}

impl JuppDescription {
    /// The servo of a joint with this role: [`Self::arm_servo`] for the arm joints,
    /// [`Self::leg_servo`] for the others.
    pub fn servo(&self, role: JointRole) -> ServoSpec {
        match role {
            JointRole::LeftArm(_) | JointRole::RightArm(_) => self.arm_servo,
            _ => self.leg_servo,
        }
    }

    /// Parses a RON description; `file` names it in errors.
    ///
    /// # Errors
    /// [`RobotsError::Parse`] with line and column, or [`RobotsError::Field`].
    pub fn parse(text: &str, file: &str) -> Result<Self, RobotsError> {
        let d: Self = ron::Options::default()
            .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
            .from_str(text)
            .map_err(|e| RobotsError::Parse {
                file: file.to_string(),
                line: e.span.start.line,
                col: e.span.start.col,
                message: e.code.to_string(),
            })?;
        d.check(file)?;
        Ok(d)
    }

    /// Reads and parses a RON description file.
    ///
    /// # Errors
    /// [`RobotsError::Io`] or the errors of [`Self::parse`].
    pub fn load(path: &Path) -> Result<Self, RobotsError> {
        let text = std::fs::read_to_string(path).map_err(|source| RobotsError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, &path.display().to_string())
    }

    fn check(&self, file: &str) -> Result<(), RobotsError> {
        let pos = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(RobotsError::field(file, field, format!("{v} must be > 0")))
            }
        };
        pos("sole_size.0", self.sole_size.0)?;
        pos("sole_size.1", self.sole_size.1)?;
        if !(self.sole_friction.is_finite() && self.sole_friction >= 0.0) {
            return Err(RobotsError::field(file, "sole_friction", "must be ≥ 0"));
        }
        if !(self.joint_damping.is_finite() && self.joint_damping >= 0.0) {
            return Err(RobotsError::field(file, "joint_damping", "must be ≥ 0"));
        }
        self.leg_servo.check(file, "leg_servo")?;
        self.arm_servo.check(file, "arm_servo")?;
        let mut seen = std::collections::HashSet::new();
        for (i, j) in self.joints.iter().enumerate() {
            if !seen.insert(j.role) {
                return Err(RobotsError::field(
                    file,
                    format!("joints[{i}].role"),
                    format!("role {:?} given twice", j.role),
                ));
            }
        }
        let need = 19;
        if seen.len() != need {
            return Err(RobotsError::field(
                file,
                "joints",
                format!(
                    "needs all {need} roles (6 per leg, 3 per arm, trunk), has {}",
                    seen.len()
                ),
            ));
        }
        for (i, p) in self.push_points.iter().enumerate() {
            let d = Vector3::new(p.direction.0, p.direction.1, p.direction.2);
            // A finite vector has a finite (or, overflowing, infinite) norm.
            if !d.iter().all(|v| v.is_finite()) || d.norm() <= 1e-9 {
                return Err(RobotsError::field(
                    file,
                    format!("push_points[{i}].direction"),
                    "must be a non-zero vector",
                ));
            }
        }
        self.gait
            .check()
            .map_err(|(f, m)| RobotsError::field(file, format!("gait.{f}"), m))?;
        self.imu
            .check()
            .map_err(|(f, m)| RobotsError::field(file, format!("imu.{f}"), m))?;
        Ok(())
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

/// Converts a URDF origin to an isometry.
pub fn urdf_pose(p: &rapier3d_urdf::urdf_rs::Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
        UnitQuaternion::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]),
    )
}

/// Parses URDF text; `file` names it in errors.
///
/// # Errors
/// [`RobotsError::Urdf`].
pub fn parse_urdf(text: &str, file: &str) -> Result<rapier3d_urdf::urdf_rs::Robot, RobotsError> {
    rapier3d_urdf::urdf_rs::read_from_string(text).map_err(|e| RobotsError::Urdf {
        file: file.to_string(),
        message: e.to_string(),
    })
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
