//! The four-phase activation profile of the slow-down reflex (docs/method.md §4.1, the
//! paper's Fig. 5), as a plain state machine driven by τ.
//!
//! 1. rise with slope `b_inc` up to `α_max = (τ_max − ε0)/(ε1 − ε0)` (1 if
//!    `τ_max ≥ ε1`), `τ_max` the largest τ of this activation;
//! 2. hold `α_max` for `t_act`;
//! 3. hold while τ stays above `ε0`;
//! 4. fall with slope `b_dec` to 0.
//!
//! If τ exceeds `τ_max` during an activation, `α_max` is raised and the profile goes
//! back to phase 1. *(Reading, not in the paper:)* if τ rises above `ε0` again
//! during phase 4 without exceeding `τ_max`, a new activation starts from the
//! current α with `α_max = max(α(τ), α)`, so α never jumps.

use serde::{Deserialize, Serialize};
use upright_core::FieldError;
use upright_core::config::{Validate, check};

/// Parameters of the slow-down profile; defaults are the paper's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SlowDownParams {
    /// Activation threshold ε0 (default 0.3).
    pub epsilon0: f64,
    /// τ at which the activation is full, ε1 (default 0.8).
    pub epsilon1: f64,
    /// Duration of phase 2, s (default 0.65).
    pub t_act: f64,
    /// Rise slope in phase 1, 1/s (default 8.33: a full rise in 10 ticks of 12 ms).
    pub b_inc: f64,
    /// Fall slope in phase 4, 1/s (default 0.833: a full fall in 100 ticks).
    pub b_dec: f64,
}

impl Default for SlowDownParams {
    fn default() -> Self {
        Self {
            epsilon0: 0.3,
            epsilon1: 0.8,
            t_act: 0.65,
            b_inc: 8.33,
            b_dec: 0.833,
        }
    }
}

impl Validate for SlowDownParams {
    fn validate(&self) -> Result<(), FieldError> {
        check::in_open_range("epsilon0", self.epsilon0, 0.0, 1.0)?;
        check::in_range("epsilon1", self.epsilon1, 0.0, 1.0)?;
        if self.epsilon1 <= self.epsilon0 {
            return Err(FieldError::new(
                "epsilon1",
                self.epsilon1,
                format!("must be greater than epsilon0 = {}", self.epsilon0),
            ));
        }
        check::non_negative("t_act", self.t_act)?;
        check::positive("b_inc", self.b_inc)?;
        check::positive("b_dec", self.b_dec)
    }
}

/// Phase of the slow-down profile (0 = idle).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SlowDownPhase {
    /// Not active.
    Idle = 0,
    /// Rising to α_max.
    Rise = 1,
    /// Holding α_max for `t_act`.
    Hold = 2,
    /// Holding while τ > ε0.
    HoldWhileUnstable = 3,
    /// Falling to 0.
    Decay = 4,
}

/// State of the slow-down profile.
#[derive(Clone, Debug, PartialEq)]
pub struct SlowDownProfile {
    params: SlowDownParams,
    phase: SlowDownPhase,
    alpha: f64,
    alpha_max: f64,
    tau_max: f64,
    timer: f64,
}

impl SlowDownProfile {
    /// An idle profile.
    pub fn new(params: SlowDownParams) -> Self {
        Self {
            params,
            phase: SlowDownPhase::Idle,
            alpha: 0.0,
            alpha_max: 0.0,
            tau_max: 0.0,
            timer: 0.0,
        }
    }

    /// Activation α ∈ [0, 1].
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// Current phase.
    pub fn phase(&self) -> SlowDownPhase {
        self.phase
    }

    /// Target of the current activation.
    pub fn alpha_max(&self) -> f64 {
        self.alpha_max
    }

    /// Largest τ of the current activation.
    pub fn tau_max(&self) -> f64 {
        self.tau_max
    }

    /// The gait speed factor `1 − α/2` ∈ [0.5, 1].
    pub fn speed_scale(&self) -> f64 {
        1.0 - 0.5 * self.alpha
    }

    fn alpha_for(&self, tau: f64) -> f64 {
        let p = &self.params;
        ((tau - p.epsilon0) / (p.epsilon1 - p.epsilon0)).clamp(0.0, 1.0)
    }

    /// Advances by `dt` seconds with instability `tau`. A non-finite τ counts as no
    /// new information (the profile continues as if τ were 0).
    pub fn update(&mut self, tau: f64, dt: f64) {
        let tau = if tau.is_finite() {
            tau.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let p = self.params.clone();
        let unstable = tau > p.epsilon0;
        match self.phase {
            SlowDownPhase::Idle => {
                if unstable {
                    self.tau_max = tau;
                    self.alpha_max = self.alpha_for(tau);
                    self.phase = SlowDownPhase::Rise;
                }
            }
            SlowDownPhase::Decay if unstable && tau <= self.tau_max => {
                // A new activation from the current level (see module docs).
                self.tau_max = tau;
                self.alpha_max = self.alpha_for(tau).max(self.alpha);
                self.phase = SlowDownPhase::Rise;
            }
            _ => {
                if tau > self.tau_max {
                    self.tau_max = tau;
                    self.alpha_max = self.alpha_for(tau).max(self.alpha);
                    self.phase = SlowDownPhase::Rise;
                }
            }
        }
        if self.phase == SlowDownPhase::HoldWhileUnstable && !unstable {
            self.phase = SlowDownPhase::Decay;
        }
        match self.phase {
            SlowDownPhase::Idle | SlowDownPhase::HoldWhileUnstable => {}
            SlowDownPhase::Rise => {
                self.alpha += p.b_inc * dt;
                if self.alpha >= self.alpha_max {
                    self.alpha = self.alpha_max;
                    self.phase = SlowDownPhase::Hold;
                    self.timer = 0.0;
                }
            }
            SlowDownPhase::Hold => {
                self.timer += dt;
                if self.timer >= p.t_act - 1e-9 {
                    self.phase = SlowDownPhase::HoldWhileUnstable;
                }
            }
            SlowDownPhase::Decay => {
                self.alpha -= p.b_dec * dt;
                if self.alpha <= 0.0 {
                    self.alpha = 0.0;
                    self.alpha_max = 0.0;
                    self.tau_max = 0.0;
                    self.phase = SlowDownPhase::Idle;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 0.012;

    /// Runs the profile over a τ sequence, returning (α, phase) per tick.
    fn drive(taus: &[f64]) -> Vec<(f64, SlowDownPhase)> {
        let mut p = SlowDownProfile::new(SlowDownParams::default());
        taus.iter()
            .map(|&t| {
                p.update(t, DT);
                (p.alpha(), p.phase())
            })
            .collect()
    }

    fn ticks(seconds: f64) -> usize {
        (seconds / DT).round() as usize
    }

    #[test]
    fn four_phases_with_the_papers_durations_and_slopes() {
        // τ = 0.55 for 1.2 s, then calm: α_max = (0.55 − 0.3)/0.5 = 0.5.
        let mut taus = vec![0.55; ticks(1.2)];
        taus.extend(vec![0.1; ticks(1.0)]);
        let out = drive(&taus);
        // Phase 1: slope b_inc = 8.33/s, reaching 0.5 after 0.5/8.33 = 60 ms = 5 ticks.
        assert_eq!(out[0].1, SlowDownPhase::Rise);
        assert!((out[0].0 - 8.33 * DT).abs() < 1e-12);
        let reach = out
            .iter()
            .position(|o| o.1 == SlowDownPhase::Hold)
            .expect("phase 2");
        assert_eq!(reach, 5, "0.5 / (8.33 × 0.012) rounds up to 5 ticks");
        assert!((out[reach].0 - 0.5).abs() < 1e-12);
        // Phase 2 lasts t_act = 0.65 s (54 ticks of 12 ms, rounded).
        let p3 = out
            .iter()
            .position(|o| o.1 == SlowDownPhase::HoldWhileUnstable)
            .expect("phase 3");
        let hold_ticks = p3 - reach;
        assert!((hold_ticks as f64 * DT - 0.65).abs() <= DT, "{hold_ticks}");
        // Phase 3 holds α_max while τ > ε0.
        assert!(
            out[p3..ticks(1.2)]
                .iter()
                .all(|o| (o.0 - 0.5).abs() < 1e-12)
        );
        // Phase 4: falls with b_dec = 0.833/s: from 0.5 to 0 in 0.6 s.
        let p4 = out
            .iter()
            .position(|o| o.1 == SlowDownPhase::Decay)
            .expect("phase 4");
        assert_eq!(p4, ticks(1.2));
        assert!((out[p4].0 - (0.5 - 0.833 * DT)).abs() < 1e-12);
        let idle = out[p4..]
            .iter()
            .position(|o| o.1 == SlowDownPhase::Idle)
            .expect("idle again")
            + p4;
        let decay_s = (idle - p4 + 1) as f64 * DT;
        assert!((decay_s - 0.5 / 0.833).abs() <= DT, "{decay_s}");
        assert_eq!(out.last().expect("ticks").0, 0.0);
    }

    #[test]
    fn saturates_at_one_above_epsilon1() {
        let out = drive(&[0.95; 30]);
        assert!((out[29].0 - 1.0).abs() < 1e-12);
        let mut p = SlowDownProfile::new(SlowDownParams::default());
        for _ in 0..30 {
            p.update(0.95, DT);
        }
        assert!((p.speed_scale() - 0.5).abs() < 1e-12, "at most halved");
    }

    #[test]
    fn rearms_to_phase_one_on_a_higher_peak() {
        // Settle at α_max = 0.2 (τ = 0.4), then a higher peak τ = 0.7 → α_max 0.8.
        let mut taus = vec![0.4; 20];
        taus.push(0.7);
        taus.extend(vec![0.35; 40]);
        let out = drive(&taus);
        assert_eq!(out[19].1, SlowDownPhase::Hold);
        assert!((out[19].0 - 0.2).abs() < 1e-12);
        assert_eq!(out[20].1, SlowDownPhase::Rise, "back to phase 1");
        assert!(
            (out[20].0 - (0.2 + 8.33 * DT)).abs() < 1e-12,
            "rises from where it was"
        );
        let top = out[20..].iter().map(|o| o.0).fold(0.0, f64::max);
        assert!((top - 0.8).abs() < 1e-12, "{top}");
    }

    #[test]
    fn below_epsilon0_never_activates() {
        assert!(drive(&[0.29; 200]).iter().all(|o| o.0 == 0.0));
    }

    #[test]
    fn nan_tau_keeps_alpha_bounded() {
        let mut taus = vec![0.9; 10];
        taus.extend([f64::NAN, f64::INFINITY, -3.0, f64::NAN]);
        for (a, _) in drive(&taus) {
            assert!((0.0..=1.0).contains(&a));
        }
    }

    #[test]
    fn params_are_checked() {
        let bad = SlowDownParams {
            epsilon1: 0.2,
            ..SlowDownParams::default()
        };
        let e = bad.validate().expect_err("ε1 < ε0");
        assert_eq!(e.field, "epsilon1");
    }
}
