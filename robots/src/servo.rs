//! Position-controlled servos: a PD law with torque and speed limits, simulated with
//! rapier's force-based joint motors; encoders with a finite resolution.
//!
//! rapier has no motor torque read-back for multibody joints, so the torque reported
//! is the PD law's, clamped as the motor clamps it.

use serde::{Deserialize, Serialize};
use upright_core::config::check;
use upright_core::{FieldError, Validate};

use crate::error::RobotBuildError;

/// The physics step at which a servo's `damping` is its motor's damping, s (see
/// [`ServoSpec::motor_damping`]): the step every shipped result was simulated at
/// until version 0.3.0.
pub const REFERENCE_DT: f64 = 0.001;

/// Parameters of one servo type.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoSpec {
    /// Position gain, N·m/rad; finite, > 0.
    pub stiffness: f64,
    /// Velocity gain, N·m·s/rad; finite, > 0.
    pub damping: f64,
    /// Torque limit, N·m; finite, > 0.
    pub max_torque: f64,
    /// Limit on the speed of the commanded position, rad/s (the set point is
    /// rate-limited each physics step); finite, > 0.
    pub max_speed: f64,
    /// Encoder resolution, rad per count (e.g. 2π/4096 = 0.00153); finite, ≥ 0 (0: no
    /// quantisation).
    pub encoder_resolution: f64,
}

impl Validate for ServoSpec {
    /// Checks that the gains, limits and speed are finite and > 0 and the encoder
    /// resolution finite and ≥ 0; the field path is inside the spec (`stiffness`).
    fn validate(&self) -> Result<(), FieldError> {
        check::positive("stiffness", self.stiffness)?;
        check::positive("damping", self.damping)?;
        check::positive("max_torque", self.max_torque)?;
        check::positive("max_speed", self.max_speed)?;
        if !(self.encoder_resolution.is_finite() && self.encoder_resolution >= 0.0) {
            return Err(FieldError::new(
                "encoder_resolution",
                self.encoder_resolution,
                "must be a finite number ≥ 0 (0: no quantisation)",
            ));
        }
        Ok(())
    }
}

impl ServoSpec {
    /// Encoder reading of angle `q`, rad, quantised to the resolution.
    pub fn encode(&self, q: f64) -> f64 {
        if self.encoder_resolution > 0.0 {
            (q / self.encoder_resolution).round() * self.encoder_resolution
        } else {
            q
        }
    }

    /// The damping to give rapier's motor at physics step `dt` (s), N·m·s/rad, so that
    /// the simulated servo behaves the same at every step.
    ///
    /// rapier integrates a motor's spring implicitly: over one step the PD law acts
    /// on the new velocity with damping `damping_rapier + stiffness · dt` (implicit
    /// Euler), so the same gains damp more at a longer step (legs: 0.66 at 1 ms,
    /// 0.72 at 2 ms). The servo is defined as simulated at [`REFERENCE_DT`], where
    /// its damping acts as `damping + stiffness · REFERENCE_DT`; at another step the
    /// motor gets `damping + stiffness · (REFERENCE_DT − dt)`, the same effective
    /// damping (exactly `damping` at the reference step, so results there are
    /// unchanged). Positive whenever [`ServoSpec::check_step`] passed.
    pub fn motor_damping(&self, dt: f64) -> f64 {
        self.damping + self.stiffness * (REFERENCE_DT - dt)
    }

    /// Checks that the servo can be simulated at physics step `dt` (s): the
    /// compensated motor damping ([`ServoSpec::motor_damping`]) stays positive.
    ///
    /// # Errors
    /// [`RobotBuildError::Field`] naming `prefix.damping`, the step and the largest step
    /// these gains allow.
    pub fn check_step(&self, file: &str, prefix: &str, dt: f64) -> Result<(), RobotBuildError> {
        if self.motor_damping(dt) > 0.0 {
            return Ok(());
        }
        Err(RobotBuildError::field(
            file,
            format!("{prefix}.damping"),
            format!(
                "{} N·m·s/rad with stiffness {} N·m/rad is too little damping for physics_dt = {dt} s: \
                 rapier's implicit motor adds stiffness · dt, and keeping the servo's effective damping \
                 needs physics_dt < {:.4} s",
                self.damping,
                self.stiffness,
                REFERENCE_DT + self.damping / self.stiffness
            ),
        ))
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

#[cfg(test)]
mod tests {
    use super::*;

    fn leg() -> ServoSpec {
        ServoSpec {
            stiffness: 60.0,
            damping: 0.6,
            max_torque: 4.0,
            max_speed: 7.0,
            encoder_resolution: 0.0,
        }
    }

    #[test]
    fn validate_refuses_a_bad_gain_naming_the_field_and_the_rule() {
        assert_eq!(leg().validate(), Ok(()));
        let bad = ServoSpec {
            stiffness: -60.0,
            ..leg()
        };
        let e = bad.validate().expect_err("negative stiffness");
        assert_eq!(e.field, "stiffness");
        assert_eq!(e.value, "-60.0");
        assert_eq!(e.reason, "must be a finite number > 0");
        let e = ServoSpec {
            encoder_resolution: f64::NAN,
            ..leg()
        }
        .validate()
        .expect_err("NaN resolution");
        assert_eq!(e.field, "encoder_resolution");
        assert!(e.reason.contains("≥ 0"), "{e}");
        // Zero resolution (no quantisation) is accepted, zero damping is not.
        let zero_res = ServoSpec {
            encoder_resolution: 0.0,
            ..leg()
        };
        assert_eq!(zero_res.validate(), Ok(()));
        let zero_damping = ServoSpec {
            damping: 0.0,
            ..leg()
        };
        assert_eq!(
            zero_damping.validate().map_err(|e| e.field),
            Err("damping".to_string())
        );
    }

    #[test]
    fn motor_damping_is_the_servo_damping_at_the_reference_step() {
        assert_eq!(
            leg().motor_damping(REFERENCE_DT).to_bits(),
            0.6f64.to_bits()
        );
    }

    #[test]
    fn effective_damping_is_the_same_at_every_step() {
        let s = leg();
        let reference = s.damping + s.stiffness * REFERENCE_DT;
        for dt in [0.0005, 0.0015, 0.002, 0.003] {
            let effective = s.motor_damping(dt) + s.stiffness * dt;
            assert!(
                (effective - reference).abs() < 1e-12,
                "dt {dt}: {effective}"
            );
        }
        assert!((s.motor_damping(0.002) - 0.54).abs() < 1e-12);
    }

    #[test]
    fn a_step_too_long_for_the_gains_is_an_error_naming_the_field() {
        let s = leg();
        assert!(s.check_step("f.ron", "leg_servo", 0.002).is_ok());
        // 0.6 / 60 + 1 ms = 11 ms is the longest step these gains allow.
        let e = s
            .check_step("f.ron", "leg_servo", 0.012)
            .expect_err("too long a step")
            .to_string();
        assert!(
            e.contains("leg_servo.damping") && e.contains("0.0110"),
            "{e}"
        );
    }
}
