//! Forward kinematics of the URDF chain from joint angles: what the robot can compute
//! on board from its encoders (centre of mass and sole poses in the trunk frame).

use nalgebra::{Isometry3, Point3, Unit, UnitQuaternion, Vector3};
use upright_core::Kinematics;

use crate::error::RobotsError;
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
    /// Sole frame in the foot link frame.
    pub sole_offset: Isometry3<f64>,
}

impl KinematicTree {
    /// Builds the tree from the URDF and the joint order of the description.
    ///
    /// # Errors
    /// [`RobotsError::Urdf`] if a named link or joint is missing or the tree is not
    /// rooted at the trunk link.
    pub fn new(
        urdf: &rapier3d_urdf::urdf_rs::Robot,
        desc: &JuppDescription,
        file: &str,
    ) -> Result<Self, RobotsError> {
        let err = |m: String| RobotsError::Urdf {
            file: file.to_string(),
            message: m,
        };
        let mut links: Vec<TreeLink> = Vec::new();
        let find_link = |name: &str| urdf.links.iter().find(|l| l.name == name);
        let root = find_link(&desc.trunk_link)
            .ok_or_else(|| err(format!("trunk link `{}` not found", desc.trunk_link)))?;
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
        });
        let mut frontier = 0;
        while frontier < links.len() {
            let parent_name = links[frontier].name.clone();
            for j in urdf.joints.iter().filter(|j| j.parent.link == parent_name) {
                let child = find_link(&j.child.link)
                    .ok_or_else(|| err(format!("link `{}` not found", j.child.link)))?;
                let axis = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
                let axis = Unit::try_new(axis, 1e-9).unwrap_or(Vector3::x_axis());
                let joint = desc.joints.iter().position(|s| s.name == j.name);
                let (m, c) = inertial(child);
                links.push(TreeLink {
                    name: child.name.clone(),
                    parent: Some(frontier),
                    origin: urdf_pose(&j.origin),
                    axis,
                    joint,
                    mass: m,
                    com: c,
                });
            }
            frontier += 1;
        }
        for (i, s) in desc.joints.iter().enumerate() {
            if !links.iter().any(|l| l.joint == Some(i)) {
                return Err(err(format!(
                    "joint `{}` (joints[{i}] of the description) is not in the URDF tree below `{}`",
                    s.name, desc.trunk_link
                )));
            }
        }
        let foot = |n: &str| {
            links
                .iter()
                .position(|l| l.name == n)
                .ok_or_else(|| err(format!("foot link `{n}` not found")))
        };
        let feet = [foot(&desc.feet.0)?, foot(&desc.feet.1)?];
        let total_mass = links.iter().map(|l| l.mass).sum();
        let (x, y, z) = desc.sole_offset;
        Ok(Self {
            links,
            total_mass,
            feet,
            sole_offset: Isometry3::translation(x, y, z),
        })
    }

    /// Pose of every link in the trunk frame for joint angles `q`, written to `out`
    /// (resized to the number of links).
    pub fn link_poses(&self, q: &[f64], out: &mut Vec<Isometry3<f64>>) {
        out.clear();
        for l in &self.links {
            let pose = match l.parent {
                None => Isometry3::identity(),
                Some(p) => {
                    let angle = l.joint.and_then(|i| q.get(i)).copied().unwrap_or(0.0);
                    let joint_frame = out[p] * l.origin;
                    // `joint_frame * Isometry(0, R)` without rotating the zero
                    // translation: the same numbers, one vector rotation less.
                    Isometry3::from_parts(
                        joint_frame.translation,
                        rotated_about(joint_frame.rotation, &l.axis, angle),
                    )
                }
            };
            out.push(pose);
        }
    }

    /// Whole-body centre of mass in the trunk frame from link poses.
    pub fn com_from_poses(&self, poses: &[Isometry3<f64>]) -> Vector3<f64> {
        let mut s = Vector3::zeros();
        for (l, p) in self.links.iter().zip(poses) {
            s += l.mass * (p * Point3::from(l.com)).coords;
        }
        s / self.total_mass
    }

    /// Index of a link by name.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }
}

/// `q * UnitQuaternion::from_axis_angle(axis, angle)`, with the same numbers, but
/// without the products with zero when `axis` is a coordinate axis (every joint of
/// Jupp's URDF): the forward kinematics runs every control tick.
pub fn rotated_about(
    q: UnitQuaternion<f64>,
    axis: &Unit<Vector3<f64>>,
    angle: f64,
) -> UnitQuaternion<f64> {
    let a = axis.as_ref();
    let (s, c) = (angle / 2.0).sin_cos();
    // nalgebra's coordinates are (i, j, k, w).
    let [x, y, z, w] = [q.coords[0], q.coords[1], q.coords[2], q.coords[3]];
    let (nx, ny, nz, nw) = if a.x == 1.0 && a.y == 0.0 && a.z == 0.0 {
        (w * s + x * c, y * c + z * s, z * c - y * s, w * c - x * s)
    } else if a.x == 0.0 && a.y == 1.0 && a.z == 0.0 {
        (x * c - z * s, w * s + y * c, z * c + x * s, w * c - y * s)
    } else if a.x == 0.0 && a.y == 0.0 && a.z == 1.0 {
        (x * c + y * s, y * c - x * s, w * s + z * c, w * c - z * s)
    } else {
        return q * UnitQuaternion::from_axis_angle(axis, angle);
    };
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(nw, nx, ny, nz))
}

/// [`Kinematics`] of Jupp from measured joint angles.
#[derive(Clone, Debug)]
pub struct JuppKinematics {
    tree: KinematicTree,
}

impl JuppKinematics {
    /// Wraps a kinematic tree.
    pub fn new(tree: KinematicTree) -> Self {
        Self { tree }
    }

    /// The tree.
    pub fn tree(&self) -> &KinematicTree {
        &self.tree
    }
}

thread_local! {
    /// Per-thread scratch for the link poses, so forward kinematics allocates only on
    /// a thread's first call (the kinematics is shared between threads by `Arc`).
    static POSES: std::cell::RefCell<Vec<Isometry3<f64>>> = const { std::cell::RefCell::new(Vec::new()) };
}

impl JuppKinematics {
    fn with_poses<R>(&self, q: &[f64], f: impl FnOnce(&[Isometry3<f64>]) -> R) -> R {
        POSES.with(|cell| match cell.try_borrow_mut() {
            Ok(mut poses) => {
                self.tree.link_poses(q, &mut poses);
                f(&poses)
            }
            // Re-entrant call (cannot happen today): fall back to a fresh buffer.
            Err(_) => {
                let mut poses = Vec::with_capacity(self.tree.links.len());
                self.tree.link_poses(q, &mut poses);
                f(&poses)
            }
        })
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
        self.with_poses(q, |poses| {
            let c = self.tree.com_from_poses(poses);
            upright_core::BodyKinematics {
                com: [c.x, c.y, c.z],
                soles: self.tree.feet.map(|f| poses[f] * self.tree.sole_offset),
            }
        })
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
                let fast = rotated_about(q, axis, angle);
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
}
