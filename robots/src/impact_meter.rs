//! The simulated robot's impact measures ([`upright_core::impact`]): per control
//! tick, the peaks of its physics steps. Reads the physics world only (it changes no
//! trajectory).
//!
//! Reads per physics step: the trunk body's velocity (its specific force), the ground
//! contacts of the top links' colliders (their normal force), and the ground's
//! contact pairs while a link other than the feet has not touched the ground yet
//! (the first touch, with the link's speed from the step before). Per tick, the
//! joints' servo torques and speeds the robot computes for its readings.

use nalgebra::Vector3;
use rapier3d::prelude::*;
use upright_core::ImpactSample;

use crate::foot_sensors::contact_sum;
use crate::physics_world::PhysicsWorld3;

/// Gravity's magnitude, m/s² (the world's, `PhysicsWorld3`).
const G: f64 = 9.81;

/// Which colliders and links the meter watches (fixed when the robot is built).
#[derive(Clone, Debug)]
pub(crate) struct ImpactParts {
    /// The ground collider.
    pub ground: ColliderHandle,
    /// The trunk body.
    pub trunk: RigidBodyHandle,
    /// Colliders of the top links (the trunk, and the link reaching highest in the
    /// standing pose if that is another).
    pub top_colliders: Vec<ColliderHandle>,
    /// Names of the top links (the trunk first).
    pub top_links: Vec<String>,
    /// Every collider of a link other than the feet, with its link's index.
    pub limb_colliders: Vec<(ColliderHandle, usize)>,
    /// Body and name of each link (tree order).
    pub links: Vec<(RigidBodyHandle, String)>,
    /// Whether each link is a foot (never a first touch).
    pub is_foot: Vec<bool>,
}

impl ImpactParts {
    /// The parts of a robot: its `links` (bodies and names, tree order, the trunk
    /// first), `feet` (indices of the foot links), and `standing` (each link's pose in
    /// the trunk frame in the standing posture, for the top link).
    pub fn new(
        world: &PhysicsWorld3,
        ground: ColliderHandle,
        links: Vec<(RigidBodyHandle, String)>,
        feet: &[usize],
        standing: &[nalgebra::Isometry3<f64>],
    ) -> Self {
        let trunk = links.first().map_or_else(RigidBodyHandle::invalid, |l| l.0);
        let colliders = |i: usize| -> Vec<ColliderHandle> {
            world
                .bodies
                .get(links[i].0)
                .map(|b| b.colliders().to_vec())
                .unwrap_or_default()
        };
        // How high each link's shapes reach standing, m above the trunk origin.
        let top_of = |i: usize| -> f64 {
            let Some(pose) = standing.get(i) else {
                return f64::NEG_INFINITY;
            };
            colliders(i)
                .iter()
                .filter_map(|&c| world.colliders.get(c))
                .map(|c| {
                    let local = c
                        .position_wrt_parent()
                        .map_or_else(nalgebra::Isometry3::identity, crate::jupp_robot::iso);
                    let at = crate::jupp_robot::pose_f32(&(pose * local));
                    f64::from(c.shape().compute_aabb(&at).maxs.z)
                })
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let mut top_colliders = colliders(0);
        let mut top_links: Vec<String> = links.first().map(|l| l.1.clone()).into_iter().collect();
        let top = (1..links.len())
            .filter(|i| !feet.contains(i))
            .max_by(|&a, &b| top_of(a).total_cmp(&top_of(b)));
        if let Some(t) = top
            && top_of(t) > top_of(0)
        {
            top_colliders.extend(colliders(t));
            top_links.push(links[t].1.clone());
        }
        let is_foot: Vec<bool> = (0..links.len()).map(|i| feet.contains(&i)).collect();
        let limb_colliders = (0..links.len())
            .filter(|&i| !is_foot[i])
            .flat_map(|i| colliders(i).into_iter().map(move |c| (c, i)))
            .collect();
        Self {
            ground,
            trunk,
            top_colliders,
            top_links,
            limb_colliders,
            links,
            is_foot,
        }
    }
}

/// The meter's state: this tick's sample, and which links have touched the ground.
#[derive(Clone, Debug, Default)]
pub(crate) struct ImpactMeter {
    sample: ImpactSample,
    touched: Vec<bool>,
    untouched_left: usize,
    prev_speed: Vec<f64>,
    prev_trunk_v: Option<Vector3<f64>>,
}

fn v3(v: Vector) -> Vector3<f64> {
    Vector3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

impl ImpactMeter {
    /// A meter for a robot of these parts with `joints` joints, nothing touched.
    pub fn new(parts: &ImpactParts, joints: usize) -> Self {
        let n = parts.links.len();
        Self {
            sample: ImpactSample {
                joint_torque_nm: vec![0.0; joints],
                joint_speed_rad_s: vec![0.0; joints],
                ..ImpactSample::default()
            },
            touched: parts.is_foot.clone(),
            untouched_left: parts.is_foot.iter().filter(|f| !**f).count(),
            prev_speed: vec![f64::NAN; n],
            prev_trunk_v: None,
        }
    }

    /// The last finished tick's sample.
    pub fn sample(&self) -> &ImpactSample {
        &self.sample
    }

    /// Starts a control tick: clears the peaks of the last.
    pub fn begin_tick(&mut self) {
        let s = &mut self.sample;
        s.top_force_n = 0.0;
        s.top_impulse_ns = 0.0;
        s.trunk_accel_m_s2 = 0.0;
        s.first_touch = None;
    }

    /// Takes the physics step just made (`dt`, s).
    pub fn after_physics_step(&mut self, world: &PhysicsWorld3, parts: &ImpactParts, dt: f64) {
        let s = &mut self.sample;
        if let Some(b) = world.bodies.get(parts.trunk) {
            let v = v3(b.linvel());
            if let Some(prev) = self.prev_trunk_v {
                let a = (v - prev) / dt;
                let sf = (a + Vector3::new(0.0, 0.0, G)).norm();
                if sf > s.trunk_accel_m_s2 {
                    s.trunk_accel_m_s2 = sf;
                }
            }
            self.prev_trunk_v = Some(v);
        }
        let force: f64 = parts
            .top_colliders
            .iter()
            .map(|&c| contact_sum(world, parts.ground, c, dt).force)
            .sum();
        if force > s.top_force_n {
            s.top_force_n = force;
        }
        s.top_impulse_ns += force * dt;
        if self.untouched_left == 0 {
            return;
        }
        for pair in world.narrow_phase.contact_pairs_with(parts.ground) {
            if !pair.has_any_active_contact() {
                continue;
            }
            let other = if pair.collider1 == parts.ground {
                pair.collider2
            } else {
                pair.collider1
            };
            let Some(&(_, link)) = parts.limb_colliders.iter().find(|(c, _)| *c == other) else {
                continue;
            };
            if self.touched[link] {
                continue;
            }
            self.touched[link] = true;
            self.untouched_left -= 1;
            if s.first_touch.is_none() {
                s.first_touch = Some((parts.links[link].1.clone(), self.prev_speed[link]));
            }
        }
        for (i, (h, _)) in parts.links.iter().enumerate() {
            if !self.touched[i]
                && let Some(b) = world.bodies.get(*h)
            {
                self.prev_speed[i] = v3(b.linvel()).norm();
            }
        }
    }

    /// Ends a control tick with the joints' servo torques (N·m) and speeds (rad/s).
    pub fn end_tick(&mut self, joint: usize, torque: f64, speed: f64) {
        if let Some(t) = self.sample.joint_torque_nm.get_mut(joint) {
            *t = torque.abs();
        }
        if let Some(v) = self.sample.joint_speed_rad_s.get_mut(joint) {
            *v = speed.abs();
        }
    }
}
