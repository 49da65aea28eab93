//! The forward-kinematics pass that runs every control tick: the [`KinematicTree`]
//! compiled into a flat list of steps, and the memory of a run's last pass
//! ([`PassMemo`], owned by the run's [`crate::kinematics::JuppBodyPass`]).
//!
//! [`KinematicTree::link_poses`] and [`KinematicTree::com_from_poses`] are the
//! reference. Both compute each link with [`child_pose`] and [`mass_moment`], so the
//! compiled pass gives their numbers bit for bit with less bookkeeping per link: each
//! step holds what its link needs (parent index, the encoder's half-angle table, the
//! joint axis classified once instead of compared every pass, the link's constant
//! parts), the trunk's constant mass moment is computed once, and a link whose angle
//! and ancestors' angles did not change since the run's last pass is kept.

use nalgebra::{Isometry3, Point3, Unit, UnitQuaternion, Vector3};

use crate::kinematics::{HalfAngleTable, KinematicTree, joint_frame};

/// A revolute joint's axis, classified once from the URDF's unit axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointAxis {
    /// Exactly (1, 0, 0).
    X,
    /// Exactly (0, 1, 0).
    Y,
    /// Exactly (0, 0, 1).
    Z,
    /// Any other unit axis.
    Other(Unit<Vector3<f64>>),
}

impl JointAxis {
    /// Classifies `axis` (a coordinate axis only if its components are exactly 0 and 1).
    pub fn of(axis: &Unit<Vector3<f64>>) -> Self {
        let a = axis.as_ref();
        match (a.x, a.y, a.z) {
            (x, y, z) if x == 1.0 && y == 0.0 && z == 0.0 => Self::X,
            (x, y, z) if x == 0.0 && y == 1.0 && z == 0.0 => Self::Y,
            (x, y, z) if x == 0.0 && y == 0.0 && z == 1.0 => Self::Z,
            _ => Self::Other(*axis),
        }
    }

    /// `q * UnitQuaternion::from_axis_angle(axis, angle)` with the same numbers, given
    /// `half = (angle / 2).sin_cos()`, without the products with zero for a coordinate
    /// axis.
    #[inline]
    pub fn rotate(
        &self,
        q: UnitQuaternion<f64>,
        angle: f64,
        half: (f64, f64),
    ) -> UnitQuaternion<f64> {
        let (s, c) = half;
        // nalgebra's coordinates are (i, j, k, w).
        let [x, y, z, w] = [q.coords[0], q.coords[1], q.coords[2], q.coords[3]];
        let (nx, ny, nz, nw) = match self {
            Self::X => (w * s + x * c, y * c + z * s, z * c - y * s, w * c - x * s),
            Self::Y => (x * c - z * s, w * s + y * c, z * c + x * s, w * c - y * s),
            Self::Z => (x * c + y * s, y * c - x * s, w * s + z * c, w * c - z * s),
            Self::Other(axis) => return q * UnitQuaternion::from_axis_angle(axis, angle),
        };
        UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(nw, nx, ny, nz))
    }
}

/// The angle of a joint in the readings `q` (0 for a link without a joint, or with a
/// reading missing from `q`), rad.
#[inline]
pub fn joint_angle(joint: Option<usize>, q: &[f64]) -> f64 {
    joint.and_then(|j| q.get(j)).copied().unwrap_or(0.0)
}

/// Pose in the trunk frame of a link from its parent's pose: `parent * origin *
/// R(axis, angle)`, with `origin` the joint frame at zero angle in the parent's frame
/// (`origin_rotated`: whether it rotates, see [`joint_frame`]) and `sin`/`cos` of half
/// the angle looked up in the encoder's `table` where it holds the angle.
#[inline]
pub fn child_pose(
    parent: &Isometry3<f64>,
    origin: &Isometry3<f64>,
    origin_rotated: bool,
    axis: &JointAxis,
    table: Option<&HalfAngleTable>,
    angle: f64,
) -> Isometry3<f64> {
    let half = match table {
        Some(t) => t.half_sin_cos(angle),
        None => (angle / 2.0).sin_cos(),
    };
    let frame = joint_frame(parent, origin, origin_rotated);
    // `frame * Isometry(0, R)` without rotating the zero translation: the same
    // numbers, one vector rotation less.
    Isometry3::from_parts(frame.translation, axis.rotate(frame.rotation, angle, half))
}

/// `mass · position` in the trunk frame of a link's centre of mass `com` (link frame,
/// m) for the link's pose `pose`, kg·m: the terms [`KinematicTree::com_from_poses`]
/// sums.
#[inline]
pub fn mass_moment(mass: f64, com: &Point3<f64>, pose: &Isometry3<f64>) -> Vector3<f64> {
    mass * (pose * com).coords
}

/// One link's part of the pass (a link other than the root).
#[derive(Clone, Debug)]
struct Step {
    /// Parent link index (smaller than the step's own); `None` for a second root,
    /// which the reference places at the trunk frame's origin.
    parent: Option<usize>,
    /// Index of the joint angle in the readings, if actuated.
    joint: Option<usize>,
    /// The joint encoder's half-angle table, if it has one.
    table: Option<HalfAngleTable>,
    axis: JointAxis,
    /// Joint frame in the parent frame at zero angle, and whether it rotates.
    origin: Isometry3<f64>,
    origin_rotated: bool,
    /// Link mass, kg, and centre of mass in the link frame, m.
    mass: f64,
    com: Point3<f64>,
}

/// A [`KinematicTree`] compiled for the per-tick pass ([`CompiledTree::update`]).
#[derive(Clone, Debug)]
pub struct CompiledTree {
    /// Steps of links 1.. in the tree's order.
    steps: Vec<Step>,
    /// Number of links (0 only for a tree without links).
    links: usize,
    /// The root's (trunk's) mass moment, kg·m: its pose is the identity.
    root_moment: Vector3<f64>,
}

impl CompiledTree {
    /// Compiles `tree` (index 0 is its root, parents come before children, as
    /// [`KinematicTree::new`] builds it).
    pub fn new(tree: &KinematicTree) -> Self {
        let steps = tree
            .links
            .iter()
            .skip(1)
            .map(|l| Step {
                parent: l.parent,
                joint: l.joint,
                table: l.joint.and_then(|j| tree.half_angle_table(j)).cloned(),
                axis: JointAxis::of(&l.axis),
                origin: l.origin,
                origin_rotated: l.origin_rotated,
                mass: l.mass,
                com: Point3::from(l.com),
            })
            .collect();
        Self {
            steps,
            links: tree.links.len(),
            root_moment: tree.links.first().map_or(Vector3::zeros(), |l| {
                mass_moment(l.mass, &Point3::from(l.com), &Isometry3::identity())
            }),
        }
    }

    /// Number of links (the root and one per step).
    pub fn len(&self) -> usize {
        self.links
    }

    /// Whether the tree has no link at all (a tree built by [`KinematicTree::new`]
    /// has at least the trunk).
    pub fn is_empty(&self) -> bool {
        self.links == 0
    }

    /// Link poses and mass moments for joint angles `q` into `memo`, recomputing only
    /// the links whose joint angle (bit for bit) or an ancestor's changed since the
    /// pass `memo` holds (`reuse`, which must be false unless `memo`'s last pass was
    /// of this tree; false recomputes every link). The numbers are those of
    /// [`KinematicTree::link_poses`] and of its links' mass moments, whatever `memo`
    /// held. Allocates only when `memo` is new.
    pub fn update(&self, q: &[f64], memo: &mut PassMemo, reuse: bool) {
        let n = self.len();
        let reuse = reuse && memo.poses.len() == n;
        if memo.poses.len() != n {
            memo.poses.resize(n, Isometry3::identity());
            memo.moments.resize(n, Vector3::zeros());
            memo.angles.resize(n, 0);
            memo.kept.resize(n, false);
        }
        if n == 0 {
            return;
        }
        // The root: identity pose, constant moment, no angle (0 as the reference reads it).
        memo.poses[0] = Isometry3::identity();
        memo.moments[0] = self.root_moment;
        memo.angles[0] = 0.0f64.to_bits();
        memo.kept[0] = reuse;
        for (k, s) in self.steps.iter().enumerate() {
            let i = k + 1;
            let angle = joint_angle(s.joint, q);
            let kept =
                reuse && memo.angles[i] == angle.to_bits() && s.parent.is_none_or(|p| memo.kept[p]);
            memo.kept[i] = kept;
            if kept {
                continue;
            }
            memo.angles[i] = angle.to_bits();
            // A second root stands at the trunk frame's origin, as in the reference.
            let Some(parent) = s.parent else {
                memo.poses[i] = Isometry3::identity();
                memo.moments[i] = mass_moment(s.mass, &s.com, &memo.poses[i]);
                continue;
            };
            let pose = child_pose(
                &memo.poses[parent],
                &s.origin,
                s.origin_rotated,
                &s.axis,
                s.table.as_ref(),
                angle,
            );
            memo.poses[i] = pose;
            memo.moments[i] = mass_moment(s.mass, &s.com, &pose);
        }
    }
}

/// One forward-kinematics pass, per link: what [`CompiledTree::update`] keeps from
/// one pass to the next.
#[derive(Clone, Debug)]
pub struct PassMemo {
    /// Bits of each link's joint angle in the pass.
    angles: Vec<u64>,
    /// Link poses in the trunk frame.
    poses: Vec<Isometry3<f64>>,
    /// `mass · CoM position` per link, kg·m.
    moments: Vec<Vector3<f64>>,
    /// Whether the link was kept from the previous pass (scratch of the pass).
    kept: Vec<bool>,
}

impl PassMemo {
    /// No pass yet.
    pub const EMPTY: Self = Self {
        angles: Vec::new(),
        poses: Vec::new(),
        moments: Vec::new(),
        kept: Vec::new(),
    };

    /// Link poses of the last pass, trunk frame (index: the tree's link index).
    pub fn poses(&self) -> &[Isometry3<f64>] {
        &self.poses
    }

    /// Mass moments (`mass · CoM position`, kg·m, trunk frame) of the last pass.
    pub fn moments(&self) -> &[Vector3<f64>] {
        &self.moments
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::jupp_description::{JUPP_RON, JUPP_URDF, JuppDescription, parse_urdf};
    use rand::SeedableRng;
    use rand_distr::{Distribution, Uniform};

    fn jupp_tree() -> KinematicTree {
        let desc = JuppDescription::parse(JUPP_RON, "jupp.ron").expect("ron");
        let urdf = parse_urdf(JUPP_URDF, "jupp.urdf").expect("urdf");
        KinematicTree::new(&urdf, &desc, "jupp.urdf").expect("tree")
    }

    fn bits(p: &Isometry3<f64>) -> Vec<u64> {
        p.translation
            .vector
            .iter()
            .chain(p.rotation.coords.iter())
            .map(|v| v.to_bits())
            .collect()
    }

    /// A full compiled pass (no reuse) gives the reference's poses and mass moments
    /// bit for bit: on Jupp's tree, on the tree with a general joint axis and a
    /// rotated joint origin, and on one with a second root; for random angles
    /// (which the encoder tables do not hold) and for too short a reading.
    #[test]
    fn compiled_pass_equals_the_reference_bit_for_bit() {
        let jupp = jupp_tree();
        let mut odd = jupp.clone();
        odd.links[3].axis = Unit::new_normalize(Vector3::new(0.3, -0.5, 0.8));
        odd.links[4].origin.rotation = UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3);
        odd.links[4].origin_rotated = true;
        let mut rooted = jupp.clone();
        rooted.links[5].parent = None;
        assert_eq!(
            JointAxis::of(&odd.links[3].axis),
            JointAxis::Other(odd.links[3].axis)
        );
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        let angle = Uniform::new(-2.0, 2.0).expect("range");
        let mut reference = Vec::new();
        for tree in [&jupp, &odd, &rooted] {
            let compiled = CompiledTree::new(tree);
            assert_eq!(compiled.len(), tree.links.len());
            let mut memo = PassMemo::EMPTY;
            for round in 0..200 {
                let n = if round % 50 == 0 { 3 } else { 19 };
                let q: Vec<f64> = (0..n).map(|_| angle.sample(&mut rng)).collect();
                compiled.update(&q, &mut memo, false);
                tree.link_poses(&q, &mut reference);
                for (i, (l, p)) in tree.links.iter().zip(&reference).enumerate() {
                    assert_eq!(bits(&memo.poses[i]), bits(p), "link {i} round {round}");
                    let m = mass_moment(l.mass, &Point3::from(l.com), p);
                    assert_eq!(
                        memo.moments[i].map(f64::to_bits),
                        m.map(f64::to_bits),
                        "moment {i} round {round}"
                    );
                }
            }
        }
    }

    /// The coordinate axes are recognised only when exact.
    #[test]
    fn axes_are_classified_exactly() {
        assert_eq!(JointAxis::of(&Vector3::x_axis()), JointAxis::X);
        assert_eq!(JointAxis::of(&Vector3::y_axis()), JointAxis::Y);
        assert_eq!(JointAxis::of(&Vector3::z_axis()), JointAxis::Z);
        let near = Unit::new_unchecked(Vector3::new(1.0, 1e-17, 0.0));
        assert_eq!(JointAxis::of(&near), JointAxis::Other(near));
        let minus = -Vector3::x_axis();
        assert_eq!(JointAxis::of(&minus), JointAxis::Other(minus));
    }

    /// A tree without links compiles to an empty pass.
    #[test]
    fn an_empty_tree_gives_an_empty_pass() {
        let mut tree = jupp_tree();
        tree.links.clear();
        let compiled = CompiledTree::new(&tree);
        assert!(compiled.is_empty());
        let mut memo = PassMemo::EMPTY;
        compiled.update(&[0.0; 19], &mut memo, true);
        assert!(memo.poses.is_empty() && memo.moments.is_empty());
    }
}
