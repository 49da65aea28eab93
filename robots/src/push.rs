//! Pushes: an impulse delivered as a constant force held for a number of physics
//! steps.
//!
//! rapier's `apply_impulse` has no effect on a multibody link, while `add_force`
//! works and stays applied until `reset_forces`. The force is held for
//! `n = max(1, round(duration / dt))` physics steps with magnitude
//! `impulse / (n · dt)`, so the delivered impulse is exact whatever the duration; the
//! test `push_delivers_exact_impulse` checks the momentum change of the robot.

use nalgebra::{Point3, Vector3};

/// A push in progress.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActivePush {
    /// Index of the link (in the robot's link table).
    pub link: usize,
    /// Point of application in the link frame, m.
    pub point: Point3<f64>,
    /// Force, world frame, N (constant during the push).
    pub force: Vector3<f64>,
    /// Physics steps still to apply.
    pub steps_left: u32,
    /// Whether the force has been added to the body.
    pub started: bool,
}

impl ActivePush {
    /// A push of `impulse` N·s along `direction` (world, unit) held for `duration` s
    /// at physics step `dt`.
    pub fn new(
        link: usize,
        point: Point3<f64>,
        direction: Vector3<f64>,
        impulse: f64,
        duration: f64,
        dt: f64,
    ) -> Self {
        let n = ((duration / dt).round() as u32).max(1);
        Self {
            link,
            point,
            force: direction * (impulse / (f64::from(n) * dt)),
            steps_left: n,
            started: false,
        }
    }
}
