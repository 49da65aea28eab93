//! The five-phase activation profile of the stop-walk reflex (docs/method.md §4.2, the
//! paper's Fig. 6), as a plain state machine.
//!
//! 0. idle; triggered when τ > ε2 (and not blocked);
//! 1. fast activation within `t_act1`, `α = 1 − (1 − u)²` with `u = t / t_act1`, so the
//!    slope is steepest at the start and zero at the transition to phase 2;
//! 2. full activation for `t_act2`;
//! 3. full activation until the standstill indicator exceeds `standstill_threshold`
//!    (or `phase3_timeout` passed, a safeguard not in the paper);
//! 4. linear deactivation within `t_act4`: the robot stands up;
//! 5. `t_act5` at zero activation with re-activation blocked, while the stability
//!    detection re-initialises; the walking speed ramps up linearly from 0 to 1.
//!
//! The paper also lists `T_act,0 = 2.4 s` without saying where it applies. Reading
//! used here: the reflex cannot trigger during the first `t_act0` seconds of a run,
//! while the attitude fusion calibrates its gyro bias (its window is also 2.4 s).

use serde::{Deserialize, Serialize};
use upright_core::FieldError;
use upright_core::config::{Validate, check};

/// Parameters of the stop-walk profile; defaults are the paper's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StopWalkParams {
    /// Trigger threshold ε2 on τ (default 0.8, = ε1 of the slow-down reflex).
    pub epsilon2: f64,
    /// Duration of the fast activation, s (default 0.6).
    pub t_act1: f64,
    /// Duration of full activation, s (default 0.6).
    pub t_act2: f64,
    /// Standstill indicator level that ends phase 3 (default 0.9).
    pub standstill_threshold: f64,
    /// Longest phase 3, s (default 4; a safeguard, not in the paper).
    pub phase3_timeout: f64,
    /// Duration of the deactivation, s (default 1.44).
    pub t_act4: f64,
    /// Duration of the blocked period with the speed ramp, s (default 2.64).
    pub t_act5: f64,
    /// No trigger during the first `t_act0` seconds of a run, s (default 2.4).
    pub t_act0: f64,
}

impl Default for StopWalkParams {
    fn default() -> Self {
        Self {
            epsilon2: 0.8,
            t_act1: 0.6,
            t_act2: 0.6,
            standstill_threshold: 0.9,
            phase3_timeout: 4.0,
            t_act4: 1.44,
            t_act5: 2.64,
            t_act0: 2.4,
        }
    }
}

impl Validate for StopWalkParams {
    fn validate(&self) -> Result<(), FieldError> {
        check::in_open_range("profile.epsilon2", self.epsilon2, 0.0, 1.0)?;
        check::positive("profile.t_act1", self.t_act1)?;
        check::non_negative("profile.t_act2", self.t_act2)?;
        check::in_open_range(
            "profile.standstill_threshold",
            self.standstill_threshold,
            0.0,
            1.0,
        )?;
        check::non_negative("profile.phase3_timeout", self.phase3_timeout)?;
        check::positive("profile.t_act4", self.t_act4)?;
        check::non_negative("profile.t_act5", self.t_act5)?;
        check::non_negative("profile.t_act0", self.t_act0)
    }
}

/// Phase of the stop-walk profile.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopWalkPhase {
    /// Not active.
    Idle = 0,
    /// Fast activation.
    Activate = 1,
    /// Full activation for a fixed time.
    Full = 2,
    /// Full activation until the robot stands still.
    UntilStill = 3,
    /// Slow deactivation: standing up.
    Deactivate = 4,
    /// Zero activation, re-activation blocked, speed ramping up.
    Blocked = 5,
}

/// State of the stop-walk profile.
#[derive(Clone, Debug, PartialEq)]
pub struct StopWalkProfile {
    params: StopWalkParams,
    phase: StopWalkPhase,
    alpha: f64,
    timer: f64,
    time: f64,
    speed_scale: f64,
}

impl StopWalkProfile {
    /// An idle profile at time 0.
    pub fn new(params: StopWalkParams) -> Self {
        Self {
            params,
            phase: StopWalkPhase::Idle,
            alpha: 0.0,
            timer: 0.0,
            time: 0.0,
            speed_scale: 1.0,
        }
    }

    /// Activation α ∈ [0, 1].
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// Current phase.
    pub fn phase(&self) -> StopWalkPhase {
        self.phase
    }

    /// Whether the gait must be stopped (phases 1–4).
    pub fn stop(&self) -> bool {
        matches!(
            self.phase,
            StopWalkPhase::Activate
                | StopWalkPhase::Full
                | StopWalkPhase::UntilStill
                | StopWalkPhase::Deactivate
        )
    }

    /// Gait speed factor: 1 when idle, ramping 0 → 1 during phase 5.
    pub fn speed_scale(&self) -> f64 {
        self.speed_scale
    }

    /// Whether a trigger would be refused now.
    pub fn blocked(&self) -> bool {
        self.phase == StopWalkPhase::Blocked || self.time < self.params.t_act0
    }

    /// Starts phase 1 now, regardless of τ, the block and the start-up time (the
    /// paper's forced stop). Does nothing while already stopping.
    pub fn force(&mut self) {
        if !self.stop() {
            self.enter(StopWalkPhase::Activate);
            self.alpha = 0.0;
        }
    }

    fn enter(&mut self, phase: StopWalkPhase) {
        self.phase = phase;
        self.timer = 0.0;
    }

    /// Advances by `dt` seconds with instability `tau` and standstill indicator
    /// `standstill` ∈ [0, 1]. Non-finite inputs count as 0.
    pub fn update(&mut self, tau: f64, standstill: f64, dt: f64) {
        let tau = if tau.is_finite() { tau } else { 0.0 };
        let standstill = if standstill.is_finite() {
            standstill
        } else {
            0.0
        };
        let p = self.params.clone();
        self.time += dt;
        if self.phase == StopWalkPhase::Idle && tau > p.epsilon2 && !self.blocked() {
            self.enter(StopWalkPhase::Activate);
        }
        self.timer += dt;
        match self.phase {
            StopWalkPhase::Idle => {
                self.alpha = 0.0;
                self.speed_scale = 1.0;
            }
            StopWalkPhase::Activate => {
                let u = (self.timer / p.t_act1).min(1.0);
                self.alpha = 1.0 - (1.0 - u) * (1.0 - u);
                self.speed_scale = 0.0;
                if u >= 1.0 - 1e-9 {
                    self.alpha = 1.0;
                    self.enter(StopWalkPhase::Full);
                }
            }
            StopWalkPhase::Full => {
                self.alpha = 1.0;
                if self.timer >= p.t_act2 - 1e-9 {
                    self.enter(StopWalkPhase::UntilStill);
                }
            }
            StopWalkPhase::UntilStill => {
                self.alpha = 1.0;
                if standstill > p.standstill_threshold || self.timer >= p.phase3_timeout - 1e-9 {
                    self.enter(StopWalkPhase::Deactivate);
                }
            }
            StopWalkPhase::Deactivate => {
                self.alpha = (1.0 - self.timer / p.t_act4).max(0.0);
                if self.alpha <= 0.0 {
                    self.enter(StopWalkPhase::Blocked);
                    self.speed_scale = 0.0;
                }
            }
            StopWalkPhase::Blocked => {
                self.alpha = 0.0;
                self.speed_scale = if p.t_act5 > 0.0 {
                    (self.timer / p.t_act5).min(1.0)
                } else {
                    1.0
                };
                if self.timer >= p.t_act5 - 1e-9 {
                    self.enter(StopWalkPhase::Idle);
                    self.speed_scale = 1.0;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 0.012;

    struct Trace {
        alpha: Vec<f64>,
        phase: Vec<StopWalkPhase>,
        scale: Vec<f64>,
    }

    /// Drives the profile: τ = 0.9 at tick `at` only, standstill from tick `still`.
    fn drive(at: usize, still: usize, n: usize) -> Trace {
        let mut p = StopWalkProfile::new(StopWalkParams::default());
        let mut t = Trace {
            alpha: vec![],
            phase: vec![],
            scale: vec![],
        };
        for k in 0..n {
            let tau = if k == at || k == at + 50 { 0.9 } else { 0.1 };
            let st = if k >= still { 1.0 } else { 0.0 };
            p.update(tau, st, DT);
            t.alpha.push(p.alpha());
            t.phase.push(p.phase());
            t.scale.push(p.speed_scale());
        }
        t
    }

    fn first(t: &Trace, ph: StopWalkPhase) -> usize {
        t.phase
            .iter()
            .position(|&p| p == ph)
            .expect("phase reached")
    }

    fn secs(ticks: usize) -> f64 {
        ticks as f64 * DT
    }

    #[test]
    fn five_phases_with_the_papers_durations() {
        let at = 300; // 3.6 s, after the 2.4 s start-up block
        let t = drive(at, 500, 1200);
        let p1 = first(&t, StopWalkPhase::Activate);
        assert_eq!(p1, at);
        let p2 = first(&t, StopWalkPhase::Full);
        assert!(
            (secs(p2 - p1) - 0.6).abs() <= DT + 1e-9,
            "T_act,1: {p1} {p2}"
        );
        // Phase 1 is fast at first and smooth into phase 2.
        let d_first = t.alpha[p1 + 1] - t.alpha[p1];
        let d_last = t.alpha[p2 - 1] - t.alpha[p2 - 2];
        assert!(d_first > 5.0 * d_last, "{d_first} vs {d_last}");
        let p3 = first(&t, StopWalkPhase::UntilStill);
        assert!((secs(p3 - p2) - 0.6).abs() <= DT + 1e-9, "T_act,2");
        let p4 = first(&t, StopWalkPhase::Deactivate);
        assert_eq!(p4, 500, "phase 3 ends when the robot stands still");
        assert!(t.alpha[p3..p4].iter().all(|&a| a == 1.0));
        let p5 = first(&t, StopWalkPhase::Blocked);
        assert!((secs(p5 - p4) - 1.44).abs() <= DT + 1e-9, "T_act,4");
        // Linear deactivation.
        let slope = (t.alpha[p4 + 10] - t.alpha[p4 + 20]) / secs(10);
        assert!((slope - 1.0 / 1.44).abs() < 1e-6, "{slope}");
        let idle = p5
            + t.phase[p5..]
                .iter()
                .position(|&p| p == StopWalkPhase::Idle)
                .expect("idle");
        assert!((secs(idle - p5) - 2.64).abs() <= DT + 1e-9, "T_act,5");
        // During phase 5 the speed ramps up from 0 to 1.
        assert!(t.scale[p5] < 0.01 && t.scale[idle - 1] > 0.99);
        assert!(t.scale[p5..idle].windows(2).all(|w| w[1] >= w[0]));
    }

    #[test]
    fn reactivation_is_blocked_in_phase_5() {
        // Second trigger 50 ticks later lands in phase 1..3 and is ignored; a
        // trigger inside phase 5 must be ignored too.
        let mut p = StopWalkProfile::new(StopWalkParams::default());
        for _ in 0..250 {
            p.update(0.0, 0.0, DT);
        }
        p.update(0.95, 0.0, DT);
        while p.phase() != StopWalkPhase::Blocked {
            p.update(0.0, 1.0, DT);
        }
        for _ in 0..50 {
            p.update(0.95, 1.0, DT);
            assert_eq!(p.phase(), StopWalkPhase::Blocked);
            assert_eq!(p.alpha(), 0.0);
        }
        while p.phase() == StopWalkPhase::Blocked {
            p.update(0.0, 1.0, DT);
        }
        p.update(0.95, 1.0, DT);
        assert_eq!(p.phase(), StopWalkPhase::Activate, "re-armed after phase 5");
    }

    #[test]
    fn no_trigger_during_startup_but_forcing_works() {
        let mut p = StopWalkProfile::new(StopWalkParams::default());
        for _ in 0..100 {
            p.update(0.99, 0.0, DT);
        }
        assert_eq!(p.phase(), StopWalkPhase::Idle, "1.2 s < T_act,0 = 2.4 s");
        p.force();
        p.update(0.0, 0.0, DT);
        assert_eq!(p.phase(), StopWalkPhase::Activate);
        assert!(p.stop());
    }

    #[test]
    fn phase3_has_a_timeout() {
        let t = drive(300, usize::MAX, 1200);
        let p3 = first(&t, StopWalkPhase::UntilStill);
        let p4 = first(&t, StopWalkPhase::Deactivate);
        assert!((secs(p4 - p3) - 4.0).abs() <= DT + 1e-9);
    }
}
