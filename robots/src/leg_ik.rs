//! The leg interface of Behnke's gait (leg extension, leg angle, foot angle) and the
//! analytic inverse kinematics from it to the six leg joints.
//!
//! Leg chain (URDF): hip yaw (z), hip roll (x), hip pitch (y) with intersecting axes at
//! the hip point; thigh; knee (y); shank; ankle pitch (y) and ankle roll (x) with
//! intersecting axes at the ankle point. The IK is the closed form of Kajita et al.
//! (ankle-to-hip vector in the foot frame).

use nalgebra::{Isometry3, Matrix3, Rotation3, Vector3};

use crate::error::RobotBuildError;
use crate::jupp_description::{JointRole, JuppDescription, LegJoint};
use crate::kinematics::KinematicTree;

/// Behnke's leg interface for one leg, relative to a *level hip frame*: origin at the
/// hip point, axes those of the trunk rotated back by the trunk lean (so x forward
/// and z up when the trunk leans by exactly the lean).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LegInterface {
    /// Leg extension η: relative shortening of the hip–ankle distance, 0 = straight
    /// leg, 0.5 = half length. Dimensionless.
    pub extension: f64,
    /// Leg angle roll, rad: positive moves the ankle to the left (+y).
    pub leg_roll: f64,
    /// Leg angle pitch, rad: positive swings the ankle backward (−x).
    pub leg_pitch: f64,
    /// Leg angle yaw, rad: positive turns the leg (and foot) to the left.
    pub leg_yaw: f64,
    /// Foot angle roll relative to the level frame, rad.
    pub foot_roll: f64,
    /// Foot angle pitch relative to the level frame, rad (positive: toes down).
    pub foot_pitch: f64,
}

/// Shortest thigh or shank a leg may have, m: the closed-form IK keeps the
/// hip–ankle distance within `[|thigh − shank| + 1 µm, thigh + shank − 1 nm]`, an empty
/// range (a panic) for a segment shorter than about 0.5 µm.
pub const MIN_LEG_SEGMENT_M: f64 = 1e-3;
/// Longest thigh or shank a leg may have, m.
pub const MAX_LEG_SEGMENT_M: f64 = 10.0;

/// Geometry of one leg, read from the URDF.
#[derive(Clone, Copy, Debug)]
pub struct LegGeometry {
    /// Hip point in the pelvis frame, m.
    pub hip: Vector3<f64>,
    /// Hip-to-knee length, m.
    pub thigh: f64,
    /// Knee-to-ankle length, m.
    pub shank: f64,
}

impl LegGeometry {
    /// Full hip–ankle length, m.
    pub fn length(&self) -> f64 {
        self.thigh + self.shank
    }
}

/// Leg and trunk geometry needed by the IK.
#[derive(Clone, Debug)]
pub struct LegKinematics {
    /// Left and right leg.
    pub legs: [LegGeometry; 2],
    /// Pelvis frame in the trunk frame at trunk-joint angle 0.
    pub pelvis_origin: Isometry3<f64>,
    /// Sole centre in the foot (ankle) frame, m.
    pub sole_offset: Vector3<f64>,
}

/// Rotation about x.
pub fn rot_x(a: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Vector3::x_axis(), a).matrix()
}
/// Rotation about y.
pub fn rot_y(a: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Vector3::y_axis(), a).matrix()
}
/// Rotation about z.
pub fn rot_z(a: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Vector3::z_axis(), a).matrix()
}

impl LegKinematics {
    /// Reads the leg geometry from the kinematic tree and checks that the chain has
    /// the structure the closed-form IK needs.
    ///
    /// # Errors
    /// [`RobotBuildError::Urdf`] naming the joint that does not fit.
    pub fn new(
        tree: &KinematicTree,
        desc: &JuppDescription,
        file: &str,
    ) -> Result<Self, RobotBuildError> {
        let err = |m: String| RobotBuildError::Urdf {
            file: file.to_string(),
            message: m,
        };
        let link_of = |role: JointRole| {
            let j = desc
                .joint_index(role)
                .ok_or_else(|| err(format!("no joint with role {role:?}")))?;
            tree.links
                .iter()
                .position(|l| l.joint == Some(j))
                .ok_or_else(|| err(format!("joint with role {role:?} not in tree")))
        };
        let trunk = link_of(JointRole::TrunkPitch)?;
        let pelvis_origin = tree.links[trunk].origin;
        let mut legs = [LegGeometry {
            hip: Vector3::zeros(),
            thigh: 0.0,
            shank: 0.0,
        }; 2];
        let axes = [
            Vector3::z(),
            Vector3::x(),
            Vector3::y(),
            Vector3::y(),
            Vector3::y(),
            Vector3::x(),
        ];
        for (side, leg) in legs.iter_mut().enumerate() {
            let role = |j: LegJoint| {
                if side == 0 {
                    JointRole::LeftLeg(j)
                } else {
                    JointRole::RightLeg(j)
                }
            };
            let mut ids = [0; 6];
            for (k, j) in LegJoint::ALL.iter().enumerate() {
                ids[k] = link_of(role(*j))?;
                let l = &tree.links[ids[k]];
                if (l.axis.into_inner() - axes[k]).norm() > 1e-6 || l.origin.rotation.angle() > 1e-9
                {
                    return Err(err(format!(
                        "joint of link `{}` must turn about {:?} with no rotated origin for the leg IK",
                        l.name, axes[k]
                    )));
                }
            }
            if tree.links[ids[0]].parent != Some(trunk) {
                return Err(err("hip yaw must be attached to the pelvis".into()));
            }
            for k in [1, 2, 5] {
                if tree.links[ids[k]].origin.translation.vector.norm() > 1e-9 {
                    return Err(err(format!(
                        "hip and ankle axes must intersect (link `{}` has an offset)",
                        tree.links[ids[k]].name
                    )));
                }
            }
            let knee = tree.links[ids[3]].origin.translation.vector;
            let ankle = tree.links[ids[4]].origin.translation.vector;
            if knee.x.abs() + knee.y.abs() + ankle.x.abs() + ankle.y.abs() > 1e-9 {
                return Err(err("knee and ankle must lie straight below the hip".into()));
            }
            let (thigh, shank) = (-knee.z, -ankle.z);
            for (what, v, link) in [("hip to knee", thigh, 3), ("knee to ankle", shank, 4)] {
                if !(v.is_finite() && (MIN_LEG_SEGMENT_M..=MAX_LEG_SEGMENT_M).contains(&v)) {
                    return Err(err(format!(
                        "the {} leg measures {v} m from {what} (link `{}`); the knee must \
                         lie below the hip and the ankle below the knee, by \
                         {MIN_LEG_SEGMENT_M} to {MAX_LEG_SEGMENT_M} m",
                        ["left", "right"][side],
                        tree.links[ids[link]].name
                    )));
                }
            }
            *leg = LegGeometry {
                hip: tree.links[ids[0]].origin.translation.vector,
                thigh,
                shank,
            };
        }
        Ok(Self {
            legs,
            pelvis_origin,
            sole_offset: tree.sole_offset.translation.vector,
        })
    }

    /// Pelvis frame in the trunk frame at trunk-joint angle `trunk_pitch`.
    pub fn pelvis_in_trunk(&self, trunk_pitch: f64) -> Isometry3<f64> {
        self.pelvis_origin * Isometry3::rotation(Vector3::y() * trunk_pitch)
    }

    /// Ankle position and foot rotation in the level hip frame for a leg interface.
    pub fn interface_to_ankle(
        &self,
        side: usize,
        li: &LegInterface,
    ) -> (Vector3<f64>, Matrix3<f64>) {
        let l = self.legs[side].length() * (1.0 - li.extension);
        let leg = rot_z(li.leg_yaw) * rot_y(li.leg_pitch) * rot_x(li.leg_roll);
        let ankle = leg * Vector3::new(0.0, 0.0, -l);
        let foot = rot_z(li.leg_yaw) * rot_y(li.foot_pitch) * rot_x(li.foot_roll);
        (ankle, foot)
    }

    /// Joint angles `[hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll]`
    /// (rad) of leg `side` (0 left, 1 right) for a leg interface, with the trunk
    /// pitched forward by `lean` relative to the level frame and the trunk joint at
    /// `trunk_pitch`.
    pub fn leg_joints(
        &self,
        side: usize,
        li: &LegInterface,
        lean: f64,
        trunk_pitch: f64,
    ) -> [f64; 6] {
        let (ankle_l, foot_l) = self.interface_to_ankle(side, li);
        let pelvis = self.pelvis_in_trunk(trunk_pitch);
        let hip_t = pelvis * nalgebra::Point3::from(self.legs[side].hip);
        let r_lean = rot_y(-lean);
        let ankle_t = hip_t.coords + r_lean * ankle_l;
        let foot_t = r_lean * foot_l;
        let rp = pelvis.rotation.to_rotation_matrix();
        let ankle_p = pelvis.inverse() * nalgebra::Point3::from(ankle_t);
        let foot_p = rp.matrix().transpose() * foot_t;
        self.ik(side, &ankle_p.coords, &foot_p)
    }

    /// Closed-form IK: joint angles for the ankle point at `ankle` and the foot
    /// rotation `foot`, both in the pelvis frame. Unreachable targets are clamped to
    /// the reachable range.
    pub fn ik(&self, side: usize, ankle: &Vector3<f64>, foot: &Matrix3<f64>) -> [f64; 6] {
        let g = &self.legs[side];
        let (a, b) = (g.thigh, g.shank);
        // Ankle-to-hip vector in the foot frame.
        let r = foot.transpose() * (g.hip - ankle);
        let c = r.norm().clamp((a - b).abs() + 1e-6, a + b - 1e-9);
        let cos_k = ((c * c - a * a - b * b) / (2.0 * a * b)).clamp(-1.0, 1.0);
        let knee = cos_k.acos();
        let ankle_roll = r.y.atan2(r.z);
        let alpha = (a * knee.sin()).atan2(a * knee.cos() + b);
        let ankle_pitch = (-r.x).atan2((r.y * r.y + r.z * r.z).sqrt()) - alpha;
        // Hip rotation Rz(yaw) Rx(roll) Ry(pitch) = foot · Rx(ar)ᵀ · Ry(knee + ap)ᵀ.
        let m = foot * rot_x(ankle_roll).transpose() * rot_y(knee + ankle_pitch).transpose();
        let hip_roll = m[(2, 1)].clamp(-1.0, 1.0).asin();
        let hip_pitch = (-m[(2, 0)]).atan2(m[(2, 2)]);
        let hip_yaw = (-m[(0, 1)]).atan2(m[(1, 1)]);
        [hip_yaw, hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll]
    }
}
