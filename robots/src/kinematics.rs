//! Forward kinematics of the URDF chain from joint angles: what the robot can compute
//! on board from its encoders (centre of mass and sole poses in the trunk frame).

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use upright_core::{BodyPass, Kinematics};

use crate::error::RobotBuildError;
use crate::fk_pass::{CompiledTree, JointAxis, PassMemo, child_pose, joint_angle, mass_moment};
use crate::jupp_description::{JuppDescription, urdf_pose};

/// One link of the tree, in topological order (parents first).
#[derive(Clone, Debug)]
pub struct TreeLink {
    /// URDF link name.
    pub name: String,
    /// Parent link index (None for the root).
    pub parent: Option<usize>,
    /// Joint frame in the parent link frame at zero angle.
    pub origin: Isometry3<f64>,
    /// Joint axis in the joint frame (unit), for a revolute joint.
    pub axis: Unit<Vector3<f64>>,
    /// Index of the joint angle in the readings order, if actuated.
    pub joint: Option<usize>,
    /// Link mass, kg.
    pub mass: f64,
    /// Centre of mass in the link frame, m.
    pub com: Vector3<f64>,
    /// Whether `origin` has a rotation ([`has_rotation`]); without one the forward
    /// kinematics skips the rotation product ([`joint_frame`]).
    pub origin_rotated: bool,
}

/// Whether `pose` rotates at all (its quaternion is not exactly the identity's).
pub fn has_rotation(pose: &Isometry3<f64>) -> bool {
    pose.rotation.coords != UnitQuaternion::<f64>::identity().coords
}

/// The kinematic tree of the robot, rooted at the trunk.
#[derive(Clone, Debug)]
pub struct KinematicTree {
    /// Links, parents before children; index 0 is the trunk.
    pub links: Vec<TreeLink>,
    /// Total mass, kg.
    pub total_mass: f64,
    /// Link indices of the left and right foot.
    pub feet: [usize; 2],
    /// Sole frame in the foot link frame, `[left, right]` (the description's
    /// [`JuppDescription::sole_offset`], mirrored in y for the right foot).
    pub sole_offset: [Isometry3<f64>; 2],
    /// Per joint (readings order), the half-angle table of its encoder, if it has a
    /// finite resolution (joints with the same resolution share one table).
    half_angles: Vec<Option<HalfAngleTable>>,
}

/// `sin` and `cos` of half a joint angle, looked up for the angles an encoder of
/// `resolution` rad per count reads (whole counts, |angle| ≤ π), computed for others.
///
/// The forward kinematics needs `(angle / 2).sin_cos()` of every joint every control
/// tick, and libm's `sin_cos` of the 19 joint angles was a quarter of the forward
/// kinematics' instructions (callgrind; 5,380 → 4,110 per pass with the table). An
/// encoder reading is `n · resolution` for a whole count n
/// ([`crate::servo::ServoSpec::encode`]); the table holds `(n · resolution / 2).sin_cos()` for
/// every n, and a lookup is taken only when the angle is that product bit for bit,
/// so the numbers are exactly those of `sin_cos` for every angle.
#[derive(Clone, Debug)]
pub struct HalfAngleTable {
    /// rad per count.
    resolution: f64,
    inv_resolution: f64,
    /// The table covers counts −max_count ..= max_count.
    max_count: i64,
    values: Arc<[(f64, f64)]>,
}

impl HalfAngleTable {
    /// Largest table built, counts on each side of zero (a resolution finer than
    /// 2π / 2¹⁷ rad gets no table).
    const MAX_COUNTS: f64 = 65_536.0;

    /// The table for an encoder of `resolution` rad per count, covering ±π (and one
    /// count more); `None` unless 2π / 2¹⁷ ≤ `resolution` < ∞.
    pub fn new(resolution: f64) -> Option<Self> {
        if !(resolution.is_finite() && resolution > 0.0) {
            return None;
        }
        let max = (std::f64::consts::PI / resolution).ceil() + 1.0;
        if max > Self::MAX_COUNTS {
            return None;
        }
        let max_count = max as i64;
        let values = (-max_count..=max_count)
            .map(|n| (n as f64 * resolution / 2.0).sin_cos())
            .collect();
        Some(Self {
            resolution,
            inv_resolution: 1.0 / resolution,
            max_count,
            values,
        })
    }

    /// `(angle / 2).sin_cos()` from the table, if `angle` is a whole number of counts
    /// within its range (bit for bit: −0 is not, +0 is).
    #[inline]
    pub fn lookup(&self, angle: f64) -> Option<(f64, f64)> {
        let x = angle * self.inv_resolution;
        if x.is_nan() || x.abs() > self.max_count as f64 {
            return None;
        }
        // The nearest count (a guess: the bitwise test below decides).
        let n = (x + 0.5f64.copysign(x)) as i64;
        if (n as f64 * self.resolution).to_bits() != angle.to_bits() {
            return None;
        }
        usize::try_from(n + self.max_count)
            .ok()
            .and_then(|i| self.values.get(i))
            .copied()
    }

    /// `(angle / 2).sin_cos()`, from the table where it covers `angle`.
    #[inline]
    pub fn half_sin_cos(&self, angle: f64) -> (f64, f64) {
        self.lookup(angle)
            .unwrap_or_else(|| (angle / 2.0).sin_cos())
    }
}

/// One table per distinct resolution, shared by the joints that have it.
fn half_angle_tables(resolutions: impl Iterator<Item = f64>) -> Vec<Option<HalfAngleTable>> {
    let mut made: Vec<HalfAngleTable> = Vec::new();
    resolutions
        .map(|r| {
            if let Some(t) = made.iter().find(|t| t.resolution.to_bits() == r.to_bits()) {
                return Some(t.clone());
            }
            let t = HalfAngleTable::new(r)?;
            made.push(t.clone());
            Some(t)
        })
        .collect()
}

impl KinematicTree {
    /// Builds the tree from the URDF and the joint order of the description.
    ///
    /// # Errors
    /// [`RobotBuildError::Field`] of the description ([`JuppDescription::source`]) if
    /// the trunk link, a foot link or a joint it names is not in the URDF `file`;
    /// [`RobotBuildError::Urdf`] if the joints form a loop, give a link two parents,
    /// or leave links of the URDF outside the tree rooted at the trunk link.
    pub fn new(
        urdf: &rapier3d_urdf::urdf_rs::Robot,
        desc: &JuppDescription,
        file: &str,
    ) -> Result<Self, RobotBuildError> {
        let err = |m: String| RobotBuildError::Urdf {
            file: file.to_string(),
            message: m,
        };
        // A name of the description that the URDF does not have: the description's
        // error, naming the URDF it was looked up in.
        let desc_err = |field: String, m: String| {
            RobotBuildError::field(desc.source_name(), field, format!("{m} (in {file})"))
        };
        let mut links: Vec<TreeLink> = Vec::new();
        let find_link = |name: &str| urdf.links.iter().find(|l| l.name == name);
        let root = find_link(&desc.trunk_link).ok_or_else(|| {
            desc_err(
                "trunk_link".into(),
                format!("link `{}` is not a link of the URDF", desc.trunk_link),
            )
        })?;
        let inertial = |l: &rapier3d_urdf::urdf_rs::Link| {
            let o = &l.inertial.origin.xyz;
            (l.inertial.mass.value, Vector3::new(o[0], o[1], o[2]))
        };
        let (m, c) = inertial(root);
        links.push(TreeLink {
            name: root.name.clone(),
            parent: None,
            origin: Isometry3::identity(),
            axis: Vector3::z_axis(),
            joint: None,
            mass: m,
            com: c,
            origin_rotated: false,
        });
        // Links already in the tree: a joint leading to one of them again (a loop, or
        // a link with two parents) is refused, else the walk below would never end.
        let mut in_tree = std::collections::HashSet::from([root.name.as_str()]);
        let mut frontier = 0;
        while frontier < links.len() {
            let parent_name = links[frontier].name.clone();
            for j in urdf.joints.iter().filter(|j| j.parent.link == parent_name) {
                let child = find_link(&j.child.link)
                    .ok_or_else(|| err(format!("link `{}` not found", j.child.link)))?;
                if !in_tree.insert(child.name.as_str()) {
                    return Err(err(format!(
                        "joint `{}` leads to link `{}`, which is already in the tree below `{}`: \
                         the joints form a loop or give a link two parents",
                        j.name, child.name, desc.trunk_link
                    )));
                }
                let axis = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
                let axis = Unit::try_new(axis, 1e-9).unwrap_or(Vector3::x_axis());
                let joint = desc.joints.iter().position(|s| s.name == j.name);
                let (m, c) = inertial(child);
                let origin = urdf_pose(&j.origin);
                links.push(TreeLink {
                    name: child.name.clone(),
                    parent: Some(frontier),
                    origin,
                    axis,
                    joint,
                    mass: m,
                    com: c,
                    origin_rotated: has_rotation(&origin),
                });
            }
            frontier += 1;
        }
        // Every link must hang from the trunk: the physics would simulate the others
        // as loose bodies, outside the robot.
        let detached: Vec<&str> = urdf
            .links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|n| !in_tree.contains(n))
            .collect();
        if !detached.is_empty() {
            let names = upright_core::error::name_list(&detached, 5);
            let parent = urdf
                .joints
                .iter()
                .find(|j| j.child.link == desc.trunk_link)
                .map(|j| {
                    format!(
                        "; the trunk link itself is the child of joint `{}` (link `{}`)",
                        j.name, j.parent.link
                    )
                })
                .unwrap_or_default();
            return Err(err(format!(
                "{} {names} {} not below the trunk link `{}` (`trunk_link` of {}): every link \
                 must hang from the trunk by a chain of joints{parent}",
                if detached.len() == 1 { "link" } else { "links" },
                if detached.len() == 1 { "is" } else { "are" },
                desc.trunk_link,
                desc.source_name(),
            )));
        }
        for (i, s) in desc.joints.iter().enumerate() {
            if !links.iter().any(|l| l.joint == Some(i)) {
                return Err(desc_err(
                    format!("joints[{i}].name"),
                    format!("joint `{}` is not a joint of the URDF", s.name),
                ));
            }
        }
        // A moving joint of the URDF that the description does not list (a name
        // misspelt in the description is named above) would be
        // simulated without a servo, swinging freely.
        if let Some(j) = urdf.joints.iter().find(|j| {
            !matches!(j.joint_type, rapier3d_urdf::urdf_rs::JointType::Fixed)
                && !desc.joints.iter().any(|s| s.name == j.name)
        }) {
            return Err(desc_err(
                "joints".into(),
                format!(
                    "joint `{}` ({:?}) is not listed, so it would swing without a servo; \
                     give it a role (Hold keeps it at its rest angle)",
                    j.name, j.joint_type
                ),
            ));
        }
        let foot = |k: usize, n: &str| {
            links.iter().position(|l| l.name == n).ok_or_else(|| {
                desc_err(
                    format!("feet.{k}"),
                    format!("link `{n}` is not a link of the URDF"),
                )
            })
        };
        let feet = [foot(0, &desc.feet.0)?, foot(1, &desc.feet.1)?];
        let total_mass = links.iter().map(|l| l.mass).sum();
        let half_angles = half_angle_tables(
            desc.joints
                .iter()
                .map(|j| desc.servo(j.role).encoder_resolution),
        );
        Ok(Self {
            links,
            total_mass,
            feet,
            sole_offset: desc
                .sole_offsets()
                .map(|(x, y, z)| Isometry3::translation(x, y, z)),
            half_angles,
        })
    }

    /// Pose of every link in the trunk frame for joint angles `q`, written to `out`
    /// (resized to the number of links).
    pub fn link_poses(&self, q: &[f64], out: &mut Vec<Isometry3<f64>>) {
        out.clear();
        for l in &self.links {
            let pose = match l.parent {
                None => Isometry3::identity(),
                Some(p) => child_pose(
                    &out[p],
                    &l.origin,
                    l.origin_rotated,
                    &JointAxis::of(&l.axis),
                    l.joint.and_then(|i| self.half_angle_table(i)),
                    joint_angle(l.joint, q),
                ),
            };
            out.push(pose);
        }
    }

    /// Whole-body centre of mass in the trunk frame from link poses.
    pub fn com_from_poses(&self, poses: &[Isometry3<f64>]) -> Vector3<f64> {
        self.com_from_moments(
            self.links
                .iter()
                .zip(poses)
                .map(|(l, p)| mass_moment(l.mass, &Point3::from(l.com), p)),
        )
    }

    /// Whole-body centre of mass from the links' mass moments, summed in link order.
    fn com_from_moments(&self, moments: impl Iterator<Item = Vector3<f64>>) -> Vector3<f64> {
        let mut s = Vector3::zeros();
        for m in moments {
            s += m;
        }
        s / self.total_mass
    }

    /// The half-angle table of joint `joint` (readings order), if its encoder has a
    /// finite resolution.
    pub fn half_angle_table(&self, joint: usize) -> Option<&HalfAngleTable> {
        self.half_angles.get(joint).and_then(Option::as_ref)
    }

    /// Index of a link by name.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }
}

/// `parent * origin`, the joint's frame at zero angle in the trunk frame, skipping the
/// quaternion product when `origin` has no rotation (`rotated` false, i.e.
/// [`has_rotation`]`(origin)` false; most joints of Jupp's URDF): the product with the
/// identity gives `parent`'s rotation back (up to the sign of a zero component), so
/// the numbers are the same.
#[inline]
pub fn joint_frame(
    parent: &Isometry3<f64>,
    origin: &Isometry3<f64>,
    rotated: bool,
) -> Isometry3<f64> {
    if !rotated {
        Isometry3::from_parts(
            Translation3::from(
                parent.translation.vector + parent.rotation * origin.translation.vector,
            ),
            parent.rotation,
        )
    } else {
        parent * origin
    }
}

/// [`Kinematics`] of Jupp from measured joint angles, on the tree compiled at
/// construction ([`CompiledTree`]); the numbers are bit for bit those of a full pass
/// ([`KinematicTree::link_poses`], [`KinematicTree::com_from_poses`]).
///
/// A run evaluates them with its own [`JuppBodyPass`] ([`Kinematics::body_pass`]),
/// which remembers its last pass and recomputes only the links whose angle or an
/// ancestor's angle changed: in walking the arms, trunk pitch and hip yaws often read
/// the same encoder count as one control tick earlier. [`Kinematics::body_in_trunk`]
/// makes a full pass each call.
#[derive(Clone, Debug)]
pub struct JuppKinematics {
    tree: Arc<KinematicTree>,
    compiled: Arc<CompiledTree>,
}

impl JuppKinematics {
    /// Wraps a kinematic tree.
    pub fn new(tree: KinematicTree) -> Self {
        Self {
            compiled: Arc::new(CompiledTree::new(&tree)),
            tree: Arc::new(tree),
        }
    }

    /// The tree.
    pub fn tree(&self) -> &KinematicTree {
        &self.tree
    }

    /// The centre of mass and sole poses of the pass `memo` holds.
    fn body_of(&self, memo: &PassMemo) -> upright_core::BodyKinematics {
        let c = self.tree.com_from_moments(memo.moments().iter().copied());
        upright_core::BodyKinematics {
            com: [c.x, c.y, c.z],
            soles: [0, 1].map(|k| memo.poses()[self.tree.feet[k]] * self.tree.sole_offset[k]),
        }
    }
}

impl Kinematics for JuppKinematics {
    fn com_in_trunk(&self, q: &[f64]) -> [f64; 3] {
        self.body_in_trunk(q).com
    }

    fn soles_in_trunk(&self, q: &[f64]) -> [Isometry3<f64>; 2] {
        self.body_in_trunk(q).soles
    }

    fn body_in_trunk(&self, q: &[f64]) -> upright_core::BodyKinematics {
        let mut memo = PassMemo::EMPTY;
        self.compiled.update(q, &mut memo, false);
        self.body_of(&memo)
    }

    fn body_pass(&self) -> Option<Box<dyn BodyPass>> {
        Some(Box::new(JuppBodyPass {
            kinematics: self.clone(),
            memo: PassMemo::EMPTY,
        }))
    }
}

/// A run's evaluator of [`JuppKinematics`]: its last pass, brought up to date each
/// tick (allocates on the first tick only).
#[derive(Clone, Debug)]
pub struct JuppBodyPass {
    kinematics: JuppKinematics,
    /// The last pass, always of `kinematics`' tree (empty before the first, which
    /// [`CompiledTree::update`] then makes in full).
    memo: PassMemo,
}

impl BodyPass for JuppBodyPass {
    fn body(&mut self, q: &[f64]) -> upright_core::BodyKinematics {
        self.kinematics.compiled.update(q, &mut self.memo, true);
        self.kinematics.body_of(&self.memo)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Uniform};

    /// The specialised product gives the generic product's numbers bit for bit, for
    /// each coordinate axis and for a general axis.
    #[test]
    fn rotated_about_equals_the_generic_product_bit_for_bit() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut uniform = |a: f64, b: f64| Uniform::new(a, b).expect("range").sample(&mut rng);
        let axes = [
            Vector3::x_axis(),
            Vector3::y_axis(),
            Vector3::z_axis(),
            Unit::new_normalize(Vector3::new(0.3, -0.5, 0.8)),
        ];
        for _ in 0..10_000 {
            let q = UnitQuaternion::from_euler_angles(
                uniform(-3.2, 3.2),
                uniform(-1.6, 1.6),
                uniform(-3.2, 3.2),
            );
            let angle = uniform(-4.0, 4.0);
            for axis in &axes {
                let fast = JointAxis::of(axis).rotate(q, angle, (angle / 2.0).sin_cos());
                let generic = q * UnitQuaternion::from_axis_angle(axis, angle);
                for k in 0..4 {
                    assert_eq!(
                        fast.coords[k].to_bits(),
                        generic.coords[k].to_bits(),
                        "axis {axis:?} angle {angle} q {q:?}"
                    );
                }
            }
        }
    }

    /// The joint frame skips the rotation product only for an origin without rotation,
    /// and gives the generic product's numbers (compared as numbers: the identity
    /// product may turn a `-0.0` into `0.0`), for random parents and every origin of
    /// Jupp's tree plus a rotated one.
    #[test]
    fn joint_frame_equals_the_generic_product() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut uniform = |a: f64, b: f64| Uniform::new(a, b).expect("range").sample(&mut rng);
        use crate::jupp_description::{JUPP_RON, JUPP_URDF, parse_urdf};
        let desc = JuppDescription::parse(JUPP_RON, "jupp.ron").expect("ron");
        let urdf = parse_urdf(JUPP_URDF, "jupp.urdf").expect("urdf");
        let tree = KinematicTree::new(&urdf, &desc, "jupp.urdf").expect("tree");
        let mut origins: Vec<Isometry3<f64>> = tree.links.iter().map(|l| l.origin).collect();
        origins.push(Isometry3::new(
            Vector3::new(0.01, -0.02, 0.03),
            Vector3::new(0.2, -0.1, 0.3),
        ));
        for l in &tree.links {
            assert_eq!(l.origin_rotated, has_rotation(&l.origin), "{}", l.name);
        }
        assert!(
            origins.iter().any(|o| !has_rotation(o)) && origins.iter().any(has_rotation),
            "both paths are exercised"
        );
        for _ in 0..2_000 {
            let parent = Isometry3::from_parts(
                Translation3::new(uniform(-0.5, 0.5), uniform(-0.5, 0.5), uniform(-0.5, 0.5)),
                UnitQuaternion::from_euler_angles(
                    uniform(-3.2, 3.2),
                    uniform(-1.6, 1.6),
                    uniform(-3.2, 3.2),
                ),
            );
            for o in &origins {
                let fast = joint_frame(&parent, o, has_rotation(o));
                let generic = parent * o;
                assert_eq!(fast.translation.vector, generic.translation.vector, "{o:?}");
                assert_eq!(fast.rotation.coords, generic.rotation.coords, "{o:?}");
            }
        }
    }

    /// The table gives `sin_cos` of the half angle bit for bit, looked up for every
    /// whole count within ±π and computed for everything else.
    #[test]
    fn half_angle_table_equals_sin_cos_bit_for_bit() {
        let res = std::f64::consts::TAU / 4096.0;
        let t = HalfAngleTable::new(res).expect("table");
        let same = |a: (f64, f64), b: (f64, f64)| {
            a.0.to_bits() == b.0.to_bits() && a.1.to_bits() == b.1.to_bits()
        };
        let servo = crate::servo::ServoSpec {
            stiffness: 1.0,
            damping: 1.0,
            max_torque: 1.0,
            max_speed: 1.0,
            encoder_resolution: res,
        };
        for n in -2049..=2049 {
            // What the encoder reads for an angle near n counts.
            let angle = servo.encode(n as f64 * res + 1e-5);
            let looked = t
                .lookup(angle)
                .unwrap_or_else(|| panic!("count {n}: {angle} not looked up"));
            assert!(same(looked, (angle / 2.0).sin_cos()), "count {n}");
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for _ in 0..20_000 {
            let angle = Uniform::new(-7.0, 7.0).expect("range").sample(&mut rng);
            assert!(
                same(t.half_sin_cos(angle), (angle / 2.0).sin_cos()),
                "{angle}"
            );
        }
        for angle in [-0.0, 0.0, 4.0, -4.0, 1e300, f64::INFINITY, f64::NAN] {
            let direct = (angle / 2.0).sin_cos();
            let got = t.half_sin_cos(angle);
            assert!(
                same(got, direct) || (got.0.is_nan() && direct.0.is_nan()),
                "{angle}"
            );
        }
        assert!(
            t.lookup(-0.0).is_none(),
            "−0 is not the count 0 bit for bit"
        );
        assert!(t.lookup(0.0).is_some());
        assert!(t.lookup(f64::NAN).is_none());
        assert!(t.lookup(4.0).is_none(), "beyond the table");
        for bad in [0.0, -1e-3, f64::NAN, f64::INFINITY, 1e-9] {
            assert!(HalfAngleTable::new(bad).is_none(), "resolution {bad}");
        }
    }

    /// The tree of the shipped description on `urdf` (`x.urdf`), the description
    /// named `my.ron`.
    fn tree_of(ron: &str, urdf: &str) -> Result<KinematicTree, RobotBuildError> {
        use crate::jupp_description::parse_urdf;
        let desc = JuppDescription::parse(ron, "my.ron").expect("ron");
        let urdf = parse_urdf(urdf, "x.urdf").expect("urdf parses");
        KinematicTree::new(&urdf, &desc, "x.urdf")
    }

    #[test]
    fn every_link_of_the_shipped_urdf_is_below_the_trunk() {
        use crate::jupp_description::{JUPP_RON, JUPP_URDF, parse_urdf};
        let urdf = parse_urdf(JUPP_URDF, "jupp.urdf").expect("urdf");
        let tree = tree_of(JUPP_RON, JUPP_URDF).expect("the shipped robot");
        assert_eq!(tree.links.len(), urdf.links.len());
        assert_eq!(tree.links[0].name, "trunk");
    }

    #[test]
    fn links_not_below_the_trunk_are_refused() {
        use crate::jupp_description::{JUPP_RON, JUPP_URDF};
        let end = "</robot>";
        assert!(JUPP_URDF.contains(end));
        // Two links that are each other's parent, and a link without any joint.
        for (extra, names) in [
            (
                r#"<link name="x1"/><link name="x2"/>
  <joint name="xa" type="fixed"><parent link="x1"/><child link="x2"/></joint>
  <joint name="xb" type="fixed"><parent link="x2"/><child link="x1"/></joint>"#,
                "links `x1`, `x2` are",
            ),
            (r#"<link name="loose"/>"#, "link `loose` is"),
        ] {
            let urdf = JUPP_URDF.replace(end, &format!("{extra}\n{end}"));
            let e = tree_of(JUPP_RON, &urdf).expect_err("detached links");
            let msg = e.to_string();
            assert!(
                matches!(e, RobotBuildError::Urdf { .. })
                    && msg.starts_with(&format!(
                        "x.urdf: {names} not below the trunk link `trunk` (`trunk_link` of my.ron)"
                    )),
                "{msg}"
            );
        }
    }

    #[test]
    fn names_the_urdf_lacks_are_errors_of_the_description() {
        use crate::jupp_description::{JUPP_RON, JUPP_URDF};
        for (from, to, expect) in [
            (
                "trunk_link: \"trunk\"",
                "trunk_link: \"torso\"",
                "my.ron: field `trunk_link`: link `torso` is not a link of the URDF (in x.urdf)",
            ),
            (
                "(name: \"l_knee\",",
                "(name: \"l_kneee\",",
                "my.ron: field `joints[3].name`: joint `l_kneee` is not a joint of the URDF \
                 (in x.urdf)",
            ),
            (
                "feet: (\"l_foot\", \"r_foot\")",
                "feet: (\"l_foot\", \"r_sole\")",
                "my.ron: field `feet.1`: link `r_sole` is not a link of the URDF (in x.urdf)",
            ),
        ] {
            assert!(JUPP_RON.contains(from), "{from}");
            let e = tree_of(&JUPP_RON.replacen(from, to, 1), JUPP_URDF).expect_err(to);
            assert!(matches!(e, RobotBuildError::Field { .. }), "{e}");
            assert_eq!(e.to_string(), expect);
        }
    }
}
