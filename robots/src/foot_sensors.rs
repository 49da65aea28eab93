//! Foot force sensors and ground contact forces, from rapier's contact impulses.
//!
//! rapier stores per contact point the normal impulse of the last step; divided by
//! the step it is the normal force. The centre of pressure is the force-weighted mean
//! of the contact points.

use nalgebra::{Isometry3, Point3};
use rapier3d::prelude::*;
use upright_core::FootForceReading;

use crate::physics_world::PhysicsWorld3;

/// Sum of normal forces and force-weighted contact points of one collider against
/// the ground, world frame.
#[derive(Clone, Copy, Debug, Default)]
pub struct ContactSum {
    /// Total normal force, N.
    pub force: f64,
    /// Σ fᵢ·pᵢ (world), N·m.
    pub moment: [f64; 3],
    /// Number of contact points with a positive impulse.
    pub points: usize,
}

impl ContactSum {
    /// Adds another sum.
    pub fn add(&mut self, o: &ContactSum) {
        self.force += o.force;
        for i in 0..3 {
            self.moment[i] += o.moment[i];
        }
        self.points += o.points;
    }

    /// Centre of pressure, world frame, if any force.
    pub fn cop(&self) -> Option<[f64; 3]> {
        (self.force > 1e-6).then(|| self.moment.map(|m| m / self.force))
    }
}

/// Contact forces between `collider` and `ground` during the last step of `dt` s.
pub fn contact_sum(
    world: &PhysicsWorld3,
    ground: ColliderHandle,
    collider: ColliderHandle,
    dt: f64,
) -> ContactSum {
    let mut sum = ContactSum::default();
    let Some(pair) = world.narrow_phase.contact_pair(ground, collider) else {
        return sum;
    };
    let Some(co) = world.colliders.get(collider) else {
        return sum;
    };
    let first_is_collider = pair.collider1 == collider;
    let pose = co.position();
    for m in pair.solver_manifolds() {
        for p in &m.points {
            let f = f64::from(p.data.impulse) / dt;
            if f <= 0.0 {
                continue;
            }
            let local = if first_is_collider {
                p.local_p1
            } else {
                p.local_p2
            };
            let w = pose * local;
            sum.force += f;
            sum.moment[0] += f * f64::from(w.x);
            sum.moment[1] += f * f64::from(w.y);
            sum.moment[2] += f * f64::from(w.z);
            sum.points += 1;
        }
    }
    sum
}

/// The foot sensor reading of one sole from its contact sum and the sole frame's
/// world pose.
pub fn foot_reading(sum: &ContactSum, sole: &Isometry3<f64>) -> FootForceReading {
    match sum.cop() {
        Some(c) => {
            let local = sole.inverse() * Point3::new(c[0], c[1], c[2]);
            FootForceReading {
                normal_force: sum.force,
                cop_x: local.x,
                cop_y: local.y,
            }
        }
        None => FootForceReading::default(),
    }
}
