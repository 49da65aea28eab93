//! The paper's standstill indicator `I_st` (docs/method.md eqn 14), a detector inside
//! the stop-walk reflex (not an `InstabilityIndicator` plugin):
//!
//! `I_st,t = γ · sig(|(φ̇_l, φ̇_s)|) + (1 − γ) · I_st,t−1`
//!
//! with a decreasing sigmoid `sig(x) = 1 / (1 + exp((x − a) / b))`: values near 1
//! mean the trunk no longer moves. The paper gives neither `a`, `b` nor this `γ`;
//! the defaults here (*reading*) put the sigmoid's midpoint at 0.15 rad/s — well
//! below walking sway rates (≈ 0.5–1 rad/s) and above sensor noise — and give the
//! filter a 0.1 s time constant.

use serde::{Deserialize, Serialize};
use upright_core::FieldError;
use upright_core::config::{Validate, check};

/// Parameters of the standstill indicator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StandstillParams {
    /// Rate magnitude at the sigmoid's midpoint, rad/s (default 0.15).
    pub a: f64,
    /// Sigmoid slope, rad/s (default 0.04).
    pub b: f64,
    /// Time constant of the recursive filter, s (default 0.1; γ per tick follows
    /// from it and the control period).
    pub time_constant: f64,
}

impl Default for StandstillParams {
    fn default() -> Self {
        Self {
            a: 0.15,
            b: 0.04,
            time_constant: 0.1,
        }
    }
}

impl Validate for StandstillParams {
    fn validate(&self) -> Result<(), FieldError> {
        check::positive("standstill.a", self.a)?;
        check::positive("standstill.b", self.b)?;
        check::non_negative("standstill.time_constant", self.time_constant)
    }
}

/// The standstill indicator's state.
#[derive(Clone, Debug, PartialEq)]
pub struct StandstillDetector {
    params: StandstillParams,
    value: f64,
}

impl StandstillDetector {
    /// A new indicator starting at 0 (moving).
    pub fn new(params: StandstillParams) -> Self {
        Self { params, value: 0.0 }
    }

    /// Current value in [0, 1].
    pub fn value(&self) -> f64 {
        self.value
    }

    /// Restarts at 0.
    pub fn reset(&mut self) {
        self.value = 0.0;
    }

    /// Feeds the attitude rates (rad/s) of one tick of `dt` seconds.
    pub fn update(&mut self, roll_rate: f64, pitch_rate: f64, dt: f64) -> f64 {
        let m = roll_rate.hypot(pitch_rate);
        if !m.is_finite() {
            return self.value;
        }
        let p = &self.params;
        let s = 1.0 / (1.0 + ((m - p.a) / p.b).exp());
        let gamma = if p.time_constant > 0.0 {
            1.0 - (-dt / p.time_constant).exp()
        } else {
            1.0
        };
        self.value = (gamma * s + (1.0 - gamma) * self.value).clamp(0.0, 1.0);
        self.value
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn still_trunk_approaches_one_moving_trunk_stays_low() {
        let mut s = StandstillDetector::new(StandstillParams::default());
        for _ in 0..100 {
            s.update(0.8, 0.3, 0.012);
        }
        assert!(s.value() < 0.01, "{}", s.value());
        for _ in 0..100 {
            s.update(0.01, 0.02, 0.012);
        }
        assert!(s.value() > 0.9, "{}", s.value());
        let v = s.value();
        s.update(f64::NAN, 0.0, 0.012);
        assert_eq!(s.value(), v, "NaN input is ignored");
    }
}
