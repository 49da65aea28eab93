//! Position-controlled servos: a PD law with torque and speed limits, simulated with
//! rapier's force-based joint motors; encoders with a finite resolution.
//!
//! rapier has no motor torque read-back for multibody joints, so the torque reported
//! is the PD law's, clamped as the motor clamps it.

use serde::{Deserialize, Serialize};

use crate::error::RobotsError;

/// Parameters of one servo type.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoSpec {
    /// Position gain, N·m/rad.
    pub stiffness: f64,
    /// Velocity gain, N·m·s/rad.
    pub damping: f64,
    /// Torque limit, N·m.
    pub max_torque: f64,
    /// Limit on the speed of the commanded position, rad/s (the set point is
    /// rate-limited each physics step).
    pub max_speed: f64,
    /// Encoder resolution, rad per count (e.g. 2π/4096 = 0.00153).
    pub encoder_resolution: f64,
}

impl ServoSpec {
    /// Checks every field.
    ///
    /// # Errors
    /// [`RobotsError::Field`] naming `prefix.field`.
    pub fn check(&self, file: &str, prefix: &str) -> Result<(), RobotsError> {
        for (name, v) in [
            ("stiffness", self.stiffness),
            ("damping", self.damping),
            ("max_torque", self.max_torque),
            ("max_speed", self.max_speed),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(RobotsError::field(
                    file,
                    format!("{prefix}.{name}"),
                    format!("{v} must be > 0"),
                ));
            }
        }
        if !(self.encoder_resolution.is_finite() && self.encoder_resolution >= 0.0) {
            return Err(RobotsError::field(
                file,
                format!("{prefix}.encoder_resolution"),
                "must be ≥ 0 (0: no quantisation)",
            ));
        }
        Ok(())
    }

    /// Encoder reading of angle `q`, rad, quantised to the resolution.
    pub fn encode(&self, q: f64) -> f64 {
        if self.encoder_resolution > 0.0 {
            (q / self.encoder_resolution).round() * self.encoder_resolution
        } else {
            q
        }
    }

    /// Torque of the PD law, clamped to the limit, N·m.
    pub fn torque(&self, target: f64, target_vel: f64, q: f64, qd: f64) -> f64 {
        (self.stiffness * (target - q) + self.damping * (target_vel - qd))
            .clamp(-self.max_torque, self.max_torque)
    }
}

/// Run-time state of one servo: its rate-limited set point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ServoState {
    /// Current set point, rad.
    pub setpoint: f64,
    /// Set-point velocity, rad/s (feed-forward for the damping term).
    pub setpoint_vel: f64,
}

impl ServoState {
    /// Moves the set point towards `goal` (rad) by at most `max_speed · dt`.
    pub fn advance(&mut self, goal: f64, goal_vel: f64, max_speed: f64, dt: f64) {
        let step = (goal - self.setpoint).clamp(-max_speed * dt, max_speed * dt);
        self.setpoint += step;
        let reached = (goal - self.setpoint).abs() < 1e-12;
        self.setpoint_vel = if reached {
            goal_vel.clamp(-max_speed, max_speed)
        } else {
            step / dt
        };
    }
}
