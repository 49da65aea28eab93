//! The leg interface of Behnke's gait (leg extension, leg angle, foot angle) and the
//! analytic inverse kinematics from it to the six leg joints.
//!
//! Leg chain (URDF): hip yaw (z), hip roll (x), hip pitch (y) with intersecting axes at
//! the hip point; thigh; knee (y); shank; ankle pitch (y) and ankle roll (x) with
//! intersecting axes at the ankle point. The IK is the closed form of Kajita et al.
//! (ankle-to-hip vector in the foot frame).

use nalgebra::{Isometry3, Matrix3, Rotation3, UnitQuaternion, Vector3};

use crate::error::RobotBuildError;
use crate::jupp_description::{JointRole, JuppDescription, LegJoint};
use crate::kinematics::{KinematicTree, has_rotation, joint_frame};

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
    /// Sole centre in the foot link frame, `[left, right]`, m.
    pub sole_offset: [Vector3<f64>; 2],
    /// Per leg and joint (kinematic order from the hip), whether the URDF axis
    /// points against the IK's, so the IK's angle is negated.
    pub flip: [[bool; 6]; 2],
    /// Whether the legs have hip yaw joints (six-joint legs); five-joint legs start
    /// at the hip roll, and their feet do not turn (`leg_yaw` is taken as 0).
    pub hip_yaw: bool,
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

/// How far a leg's hip yaw axis may pass from the hip point (where the hip roll and
/// pitch axes meet), m: the IK turns the leg about the hip point, so a yaw axis off it
/// by `d` puts a turned foot up to `d` off its target (the OP3's misses by 0.1 mm).
pub const HIP_YAW_MISS_M: f64 = 2e-3;
/// How far a joint's axis may be turned from the IK's, as the sine of the angle: a
/// URDF exported from CAD writes a quarter turn as `1.5708` (3.7e-6 rad off), and an
/// axis off by 1e-4 rad moves a foot 26 µm at the end of a 0.26 m leg.
const AXIS_TOL: f64 = 1e-4;
/// How far the axes the IK needs to meet (hip roll and pitch, ankle pitch and roll)
/// may pass each other, and the knee and ankle may lie off the hip's vertical, m: the
/// tenth of a millimetre to which CAD exports round their offsets, an error the IK then
/// makes in the foot's place.
const MEET_TOL_M: f64 = 2e-4;

/// The IK's axis of each leg joint in the trunk frame at the zero pose: hip yaw z,
/// hip roll x, hip pitch y, knee y, ankle pitch y, ankle roll x.
const LEG_AXES: [Vector3<f64>; 6] = [
    Vector3::new(0.0, 0.0, 1.0),
    Vector3::new(1.0, 0.0, 0.0),
    Vector3::new(0.0, 1.0, 0.0),
    Vector3::new(0.0, 1.0, 0.0),
    Vector3::new(0.0, 1.0, 0.0),
    Vector3::new(1.0, 0.0, 0.0),
];

/// Whether `axis` (unit) lies along `canonical` or against it: `Some(true)` against
/// (the joint's angle is negated), `Some(false)` along, `None` neither (within the
/// sine [`AXIS_TOL`]).
pub(crate) fn axis_sense(axis: &Vector3<f64>, canonical: &Vector3<f64>) -> Option<bool> {
    let dot = axis.dot(canonical);
    ((axis - canonical * dot.signum()).norm() <= AXIS_TOL).then_some(dot < 0.0)
}

impl LegKinematics {
    /// Reads the leg geometry from the kinematic tree and checks that the chain has
    /// the structure the closed-form IK needs: from the pelvis (the trunk joint's
    /// link, or the trunk itself for a robot without one) the six joints in order, or
    /// the five from the hip roll for legs without hip yaw (fixed links between them
    /// allowed), at the zero pose turning about ±z, ±x,
    /// ±y, ±y, ±y, ±x of the trunk frame however their frames are rotated, the hip
    /// roll and pitch axes meeting at the hip point (the yaw axis within
    /// [`HIP_YAW_MISS_M`] of it), the ankle axes meeting at the ankle point, and hip,
    /// knee axis and ankle in a vertical line with the knee and ankle below the hip.
    /// A joint turning about the negative axis gets its angle negated.
    ///
    /// # Errors
    /// [`RobotBuildError::Urdf`] naming the joint or link that does not fit.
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
        // Five-joint legs (no hip yaw; the description checks both legs alike): the
        // chain starts at the hip roll, a yaw of 0 at the hip point standing in for
        // the missing joint.
        let hip_yaw = desc.has_hip_yaws();
        let first = if hip_yaw { 0 } else { 1 };
        // The pelvis: the link the legs hang from. Its frame for the IK is the
        // trunk's orientation at its origin (turned by the trunk joint about y).
        let (pelvis, pelvis_origin, pelvis_rot) = match desc.joint_index(JointRole::TrunkPitch) {
            Some(_) => {
                let t = link_of(JointRole::TrunkPitch)?;
                let o = tree.links[t].origin;
                if tree.links[t].parent != Some(0) {
                    return Err(err(format!(
                        "the trunk joint's link `{}` must hang from the trunk link `{}`",
                        tree.links[t].name, tree.links[0].name
                    )));
                }
                if tree.links[t].origin_rotated {
                    (
                        t,
                        Isometry3::from_parts(o.translation, UnitQuaternion::identity()),
                        Some(o.rotation),
                    )
                } else {
                    (t, o, None)
                }
            }
            None => (0, Isometry3::identity(), None),
        };
        let mut legs = [LegGeometry {
            hip: Vector3::zeros(),
            thigh: 0.0,
            shank: 0.0,
        }; 2];
        let mut flip = [[false; 6]; 2];
        for (side, leg) in legs.iter_mut().enumerate() {
            let role = |j: LegJoint| {
                if side == 0 {
                    JointRole::LeftLeg(j)
                } else {
                    JointRole::RightLeg(j)
                }
            };
            let mut ids = [0; 6];
            for (k, j) in LegJoint::ALL.iter().enumerate().skip(first) {
                ids[k] = link_of(role(*j))?;
            }
            // Each joint's link below the previous one (the pelvis for the hip yaw),
            // with only unactuated links between: the zero pose of each relative to
            // the previous, composed from the joint frames.
            let mut rel = [Isometry3::identity(); 6];
            for k in first..6 {
                let above = if k == first { pelvis } else { ids[k - 1] };
                let mut path = vec![ids[k]];
                let mut at = ids[k];
                while let Some(p) = tree.links[at].parent {
                    if p == above {
                        break;
                    }
                    if tree.links[p].joint.is_some() || p == 0 {
                        return Err(err(format!(
                            "the {} leg's {:?} joint (link `{}`) must hang from {} \
                             through fixed joints only; it hangs from link `{}`",
                            ["left", "right"][side],
                            LegJoint::ALL[k],
                            tree.links[ids[k]].name,
                            if k == first {
                                format!("the pelvis link `{}`", tree.links[above].name)
                            } else {
                                format!(
                                    "the {:?} joint's link `{}`",
                                    LegJoint::ALL[k - 1],
                                    tree.links[above].name
                                )
                            },
                            tree.links[p].name
                        )));
                    }
                    path.push(p);
                    at = p;
                }
                let mut pose = tree.links[path[path.len() - 1]].origin;
                for &l in path.iter().rev().skip(1) {
                    pose = joint_frame(&pose, &tree.links[l].origin, tree.links[l].origin_rotated);
                }
                rel[k] = pose;
            }
            // Zero-pose poses in the pelvis frame, then trunk-aligned.
            let mut abs = [Isometry3::identity(); 6];
            abs[0] = rel[0];
            for k in 1..6 {
                abs[k] = joint_frame(&abs[k - 1], &rel[k], has_rotation(&rel[k]));
            }
            if let Some(r) = pelvis_rot {
                for a in &mut abs {
                    *a = Isometry3::from_parts(
                        nalgebra::Translation3::from(r * a.translation.vector),
                        r * a.rotation,
                    );
                }
            }
            for k in first..6 {
                let l = &tree.links[ids[k]];
                let a = abs[k].rotation * l.axis.into_inner();
                let Some(against) = axis_sense(&a, &LEG_AXES[k]) else {
                    return Err(err(format!(
                        "joint of link `{}` ({:?} of the {} leg) turns about ({:.3}, {:.3}, {:.3}) \
                         in the trunk frame at the zero pose; the leg IK needs ({}, {}, {}) or \
                         the opposite",
                        l.name,
                        LegJoint::ALL[k],
                        ["left", "right"][side],
                        a.x,
                        a.y,
                        a.z,
                        LEG_AXES[k].x,
                        LEG_AXES[k].y,
                        LEG_AXES[k].z
                    )));
                };
                flip[side][k] = against;
            }
            let p = abs.map(|a| a.translation.vector);
            let name = |k: usize| tree.links[ids[k]].name.clone();
            // Hip point: where the roll axis (along x through p[1]) meets the pitch
            // axis (along y through p[2]); the ankle point likewise, pitch (p[4])
            // and roll (p[5]): an x-line and a y-line meet where they share z.
            for (joint, a, b) in [("hip", 1, 2), ("ankle", 5, 4)] {
                let apart = (p[a].z - p[b].z).abs();
                if apart > MEET_TOL_M {
                    return Err(err(format!(
                        "{joint} roll and {joint} pitch axes must intersect: links `{}` and \
                         `{}` are {apart:.6} m apart in height",
                        name(a),
                        name(b),
                    )));
                }
            }
            let hip = Vector3::new(p[2].x, p[1].y, p[1].z);
            let miss = ((hip.x - p[0].x).powi(2) + (hip.y - p[0].y).powi(2)).sqrt();
            if hip_yaw && miss > HIP_YAW_MISS_M {
                return Err(err(format!(
                    "the hip yaw axis (link `{}`) passes {miss:.4} m from the hip point, \
                     where hip roll and pitch meet; at most {HIP_YAW_MISS_M} m",
                    name(0)
                )));
            }
            let ankle_y = p[5].y;
            // Knee and ankle straight below the hip: the knee axis (along y) at the
            // hip's x, the ankle point at the hip's x and y.
            let straight =
                (p[3].x - hip.x).abs() + (p[4].x - hip.x).abs() + (ankle_y - hip.y).abs();
            if straight > MEET_TOL_M {
                return Err(err("knee and ankle must lie straight below the hip".into()));
            }
            // Each segment's drop from its joint's own offset (exact sums for a
            // chain without offsets at the hip and ankle).
            let down = |k: usize| -(abs[k - 1].rotation * rel[k].translation.vector).z;
            let thigh = down(3) + (hip.z - p[2].z);
            let shank = down(4);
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
            *leg = LegGeometry { hip, thigh, shank };
        }
        Ok(Self {
            legs,
            pelvis_origin,
            sole_offset: tree.sole_offset.map(|o| o.translation.vector),
            flip,
            hip_yaw,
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
    /// `trunk_pitch`. Five-joint legs ([`Self::hip_yaw`] false) take `leg_yaw` as 0,
    /// get a hip yaw of 0 and the sole's normal as asked, its yaw what the leg gives
    /// ([`Self::ik_five`]).
    pub fn leg_joints(
        &self,
        side: usize,
        li: &LegInterface,
        lean: f64,
        trunk_pitch: f64,
    ) -> [f64; 6] {
        let li = LegInterface {
            leg_yaw: if self.hip_yaw { li.leg_yaw } else { 0.0 },
            ..*li
        };
        let (ankle_l, foot_l) = self.interface_to_ankle(side, &li);
        let pelvis = self.pelvis_in_trunk(trunk_pitch);
        let hip_t = pelvis * nalgebra::Point3::from(self.legs[side].hip);
        let r_lean = rot_y(-lean);
        let ankle_t = hip_t.coords + r_lean * ankle_l;
        let foot_t = r_lean * foot_l;
        let rp = pelvis.rotation.to_rotation_matrix();
        let ankle_p = pelvis.inverse() * nalgebra::Point3::from(ankle_t);
        let foot_p = rp.matrix().transpose() * foot_t;
        let mut q = if self.hip_yaw {
            self.ik(side, &ankle_p.coords, &foot_p)
        } else {
            self.ik_five(side, &ankle_p.coords, &foot_p)
        };
        for (q, &f) in q.iter_mut().zip(&self.flip[side]) {
            if f {
                *q = -*q;
            }
        }
        q
    }

    /// Closed-form IK of a five-joint leg (hip yaw 0): joint angles for the ankle point
    /// at `ankle` (pelvis frame) and the sole's normal of the foot rotation `foot`,
    /// whose yaw the leg cannot choose. The hip roll turns the leg's plane through the
    /// ankle, hip pitch and knee reach it in that plane, and the ankle pitch and roll
    /// turn the sole's normal to the asked one. Unreachable targets are clamped to the
    /// reachable range; the returned hip yaw is 0.
    pub fn ik_five(&self, side: usize, ankle: &Vector3<f64>, foot: &Matrix3<f64>) -> [f64; 6] {
        let g = &self.legs[side];
        let (a, b) = (g.thigh, g.shank);
        let p = ankle - g.hip;
        // The leg's plane: p = Rx(roll) · v with v in the x-z plane, pointing down.
        let hip_roll = p.y.atan2(-p.z);
        let (x, z) = (p.x, -p.y.hypot(p.z));
        let c = x.hypot(z).clamp((a - b).abs() + 1e-6, a + b - 1e-9);
        let cos_k = ((c * c - a * a - b * b) / (2.0 * a * b)).clamp(-1.0, 1.0);
        let knee = cos_k.acos();
        // v's angle from straight down, towards −x, is hip pitch plus the angle the
        // bent knee puts between the thigh and the hip–ankle line.
        let hip_pitch = (-x).atan2(-z) - (b * knee.sin()).atan2(a + b * knee.cos());
        // Sole normal in the leg's plane frame: Ry(β) Rx(ankle roll) ẑ = m.
        let m = rot_x(hip_roll).transpose() * (foot * Vector3::z());
        let ankle_roll = (-m.y).clamp(-1.0, 1.0).asin();
        let beta = m.x.atan2(m.z);
        let ankle_pitch = beta - hip_pitch - knee;
        [0.0, hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll]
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
