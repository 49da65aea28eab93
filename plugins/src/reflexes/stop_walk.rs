//! `stop_walk`: the reflex for strong instability (docs/method.md §4.2). Above ε2 it stops
//! the gait (the gait engine waits for the next touchdown and places the last step
//! for the stand) and crouches, holds until the trunk stands still (eqn 14), stands
//! up, blocks re-activation while detection re-initialises, then lets walking resume
//! with the speed ramping up.
//!
//! Crouch depth is either fixed, or set from the capture point's dynamic stability
//! (the paper's "dynamic crouch": depth proportional to the signed distance of the
//! capture point to the support-polygon border, read from a signal such as
//! `cp.dynamic_stability`). The depth follows that signal during phase 1 (while the
//! robot goes down) and is then frozen until the reflex releases.

use serde::{Deserialize, Serialize};
use upright_core::config::{ConfigError, Validate, check};
use upright_core::{
    BuildContext, FieldError, InitContext, Observation, PluginError, PluginFactory,
    PluginRegistration, Reflex, ReflexOutput, SignalId, StepTarget,
};

use crate::standstill::{StandstillDetector, StandstillParams};
use crate::step_placement::{CaptureDeviation, StepPlacementConfig, step_shift};
use crate::stop_walk_profile::{StopWalkParams, StopWalkPhase, StopWalkProfile};

/// How far the capture point's deviation `dev` (`[x, y]` in H, m) lies *ahead*
/// along the sagittal walking direction of a gait walking at `speed` (`[x m/s,
/// y m/s, θ rad/s]`): `dev[0]`, or `−dev[0]` while the gait walks backward
/// (`speed[0] < 0`). A robot walking backward is ahead when pushed backward: it
/// recovers by walking on, as a forward walker pushed forward does.
pub fn ahead_along_walking(dev: [f64; 2], speed: [f64; 3]) -> f64 {
    if speed[0] < 0.0 { -dev[0] } else { dev[0] }
}

/// How deep to crouch while stopped.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum CrouchMode {
    /// A fixed depth in [0, 1].
    Fixed {
        /// Crouch depth (1 = the robot's deepest crouch).
        depth: f64,
    },
    /// Depth proportional to the dynamic stability (capture-point margin, m).
    Dynamic {
        /// Full signal name of the margin, e.g. "cp.dynamic_stability" (m, positive
        /// inside the support polygon).
        signal: String,
        /// Margin giving the full depth `max_depth`, m (default 0.03).
        reference_distance: f64,
        /// Depth when the margin is zero or negative (default 0.2).
        min_depth: f64,
        /// Depth at `reference_distance` and beyond (default 1.0).
        max_depth: f64,
    },
}

impl Default for CrouchMode {
    fn default() -> Self {
        Self::Fixed { depth: 1.0 }
    }
}

/// Config of `stop_walk`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StopWalkConfig {
    /// Id of the indicator whose τ triggers the reflex (default "attitude").
    pub indicator: String,
    /// The activation profile (the paper's values by default).
    pub profile: StopWalkParams,
    /// The standstill indicator of eqn 14.
    pub standstill: StandstillParams,
    /// Crouch depth: `Fixed(depth: 1.0)` (default) or
    /// `Dynamic(signal: "cp.dynamic_stability", reference_distance: 0.03,
    /// min_depth: 0.2, max_depth: 1.0)`.
    pub crouch: CrouchMode,
    /// Placement of the stop's steps from the capture point
    /// ([`crate::step_placement`]); `None` leaves it to the gait.
    pub placement: Option<StepPlacementConfig>,
    /// Do not trigger (keep walking) while the capture point is this far or more
    /// *ahead* of its undisturbed value, m, in [0, 1] (needs `placement` and its
    /// indicator; default `Some(0.02)`; `None`: never defer). Ahead is along the
    /// sagittal walking direction: forward, or backward while the gait walks
    /// backward (its speed's x below zero). A robot pushed the way it walks
    /// recovers better by walking on than by stopping; the trigger comes as soon as
    /// the deviation has dropped while τ is still above ε2. A forced stop is never
    /// deferred. 0.02 (and 0.01) fell least on Jupp of the values tried on
    /// `scenarios/demo.ron`'s pushes (measurements: docs/jupp.md,
    /// "StopWalkConfig::defer_forward").
    pub defer_forward: Option<f64>,
    /// While the stop is deferred because the capture point is ahead, and for this
    /// long after, s, in [−1, 60], the reflex sets a speed floor of 1 so that a
    /// slow-down reflex cannot take the speed the robot needs to step out of the push
    /// (default 1.0; negative: no floor). Without the floor Jupp fell on
    /// `scenarios/demo.ron`'s pushes more often than with no reaction; longer holds
    /// changed nothing (measurements: docs/jupp.md, "StopWalkConfig::forward_hold_s").
    pub forward_hold_s: f64,
}

impl Default for StopWalkConfig {
    fn default() -> Self {
        Self {
            indicator: "attitude".into(),
            profile: StopWalkParams::default(),
            standstill: StandstillParams::default(),
            crouch: CrouchMode::default(),
            placement: Some(StepPlacementConfig::default()),
            defer_forward: Some(0.02),
            forward_hold_s: 1.0,
        }
    }
}

impl Validate for StopWalkConfig {
    fn validate(&self) -> Result<(), FieldError> {
        self.profile.validate()?;
        self.standstill.validate()?;
        if let Some(p) = &self.placement {
            p.validate()?;
        }
        if let Some(d) = self.defer_forward {
            check::in_range("defer_forward", d, 0.0, 1.0)?;
        }
        check::in_range("forward_hold_s", self.forward_hold_s, -1.0, 60.0)?;
        match &self.crouch {
            CrouchMode::Fixed { depth } => check::in_range("depth", *depth, 0.0, 1.0),
            CrouchMode::Dynamic {
                reference_distance,
                min_depth,
                max_depth,
                ..
            } => {
                check::positive("reference_distance", *reference_distance)?;
                check::in_range("min_depth", *min_depth, 0.0, 1.0)?;
                check::in_range("max_depth", *max_depth, *min_depth, 1.0)
            }
        }
    }
}

/// The reflex.
#[derive(Clone, Debug)]
pub struct StopWalk {
    cfg: StopWalkConfig,
    indicator: usize,
    margin: Option<SignalId>,
    profile: StopWalkProfile,
    standstill: StandstillDetector,
    depth: f64,
    /// Signals `cp_x, cp_y, sole_l_x, sole_l_y, sole_r_x, sole_r_y` of the placement.
    cp: Option<[SignalId; 6]>,
    deviation: Option<CaptureDeviation>,
    /// Time since the capture point was last ahead by `defer_forward`, s.
    since_ahead: f64,
}

impl StopWalk {
    /// A reflex with this config (wired by `init`).
    pub fn new(cfg: StopWalkConfig) -> Self {
        Self {
            profile: StopWalkProfile::new(cfg.profile.clone()),
            standstill: StandstillDetector::new(cfg.standstill.clone()),
            depth: match cfg.crouch {
                CrouchMode::Fixed { depth } => depth,
                CrouchMode::Dynamic { min_depth, .. } => min_depth,
            },
            deviation: cfg
                .placement
                .as_ref()
                .map(|p| CaptureDeviation::new(p.bins, p.learn_rate, p.min_samples)),
            cfg,
            indicator: 0,
            margin: None,
            cp: None,
            since_ahead: f64::INFINITY,
        }
    }

    /// Capture point minus the sole midpoint (H, m), from the placement signals.
    fn capture_rel(&self, obs: &Observation) -> Option<[f64; 2]> {
        let ids = self.cp?;
        let v = ids.map(|id| obs.signal(id));
        let rel = [v[0] - 0.5 * (v[2] + v[4]), v[1] - 0.5 * (v[3] + v[5])];
        rel.iter().all(|x| x.is_finite()).then_some(rel)
    }

    fn dynamic_depth(&self, obs: &Observation) -> f64 {
        match (&self.cfg.crouch, self.margin) {
            (
                CrouchMode::Dynamic {
                    reference_distance,
                    min_depth,
                    max_depth,
                    ..
                },
                Some(id),
            ) => {
                let m = obs.signal(id);
                if !m.is_finite() {
                    return *min_depth;
                }
                let u = (m / reference_distance).clamp(0.0, 1.0);
                min_depth + u * (max_depth - min_depth)
            }
            (CrouchMode::Fixed { depth }, _) => *depth,
            (CrouchMode::Dynamic { min_depth, .. }, None) => *min_depth,
        }
    }
}

impl Reflex for StopWalk {
    fn signal_names(&self) -> Vec<String> {
        vec![
            "standstill".into(),
            "crouch_depth".into(),
            "blocked".into(),
            "speed_scale".into(),
            "placement".into(),
            "cp_dev_x".into(),
            "cp_dev_y".into(),
            "shift_x".into(),
            "shift_y".into(),
            "deferred".into(),
        ]
    }

    fn init(&mut self, ctx: &InitContext<'_>) -> Result<(), PluginError> {
        self.indicator = ctx.indicator(&self.cfg.indicator)?;
        if let CrouchMode::Dynamic { signal, .. } = &self.cfg.crouch {
            self.margin = Some(ctx.signal(signal)?);
        }
        self.cp = None;
        if let Some(p) = &self.cfg.placement
            && ctx.indicator_ids.contains(&p.indicator)
        {
            let names = [
                "cp_x", "cp_y", "sole_l_x", "sole_l_y", "sole_r_x", "sole_r_y",
            ];
            let mut ids = [SignalId(0); 6];
            for (id, n) in ids.iter_mut().zip(names) {
                *id = ctx.signal(&format!("{}.{n}", p.indicator))?;
            }
            self.cp = Some(ids);
        }
        Ok(())
    }

    fn update(&mut self, obs: &Observation, out: &mut [f64]) -> ReflexOutput {
        let tau = obs.tau.get(self.indicator).copied().unwrap_or(0.0);
        let (roll_rate, pitch_rate) = match obs.attitude {
            Some(a) => (a.roll_rate, a.pitch_rate),
            None => (obs.raw.imu.gyro_roll, obs.raw.imu.gyro_pitch),
        };
        let standstill = self.standstill.update(roll_rate, pitch_rate, obs.dt);
        let phase = obs.raw.gait.phase;
        let rel = self.capture_rel(obs);
        let dev = match (&self.deviation, rel) {
            (Some(model), Some(rel)) if self.cfg.placement.is_some() => model.deviation(phase, rel),
            _ => [f64::NAN; 2],
        };
        let along = ahead_along_walking(dev, obs.raw.gait.speed);
        let ahead = self.cfg.defer_forward.is_some_and(|d| along >= d);
        let deferred = self.profile.phase() == StopWalkPhase::Idle && ahead;
        self.since_ahead = if ahead {
            0.0
        } else {
            self.since_ahead + obs.dt
        };
        self.profile
            .update(if deferred { 0.0 } else { tau }, standstill, obs.dt);
        match self.profile.phase() {
            StopWalkPhase::Activate => self.depth = self.dynamic_depth(obs),
            StopWalkPhase::Idle => self.depth = self.dynamic_depth(obs),
            _ => {}
        }
        let alpha = self.profile.alpha();
        let mut step_target = None;
        if let (Some(p), Some(model), Some(rel)) = (&self.cfg.placement, &mut self.deviation, rel) {
            let undisturbed = self.profile.phase() == StopWalkPhase::Idle
                && obs.raw.gait.walking
                && tau < p.learn_below;
            if undisturbed {
                model.learn(phase, rel);
            }
            if self.profile.stop() {
                step_target = Some(StepTarget {
                    shift: step_shift(dev, p.gain, p.max_shift),
                });
            }
        }
        let shift = step_target.map_or([f64::NAN; 2], |t| t.shift);
        out[0] = standstill;
        out[1] = self.depth;
        out[2] = f64::from(u8::from(self.profile.blocked()));
        out[3] = self.profile.speed_scale();
        out[4] = f64::from(u8::from(step_target.is_some()));
        out[5] = dev[0];
        out[6] = dev[1];
        out[7] = shift[0];
        out[8] = shift[1];
        out[9] = f64::from(u8::from(deferred && tau > self.cfg.profile.epsilon2));
        ReflexOutput {
            activation: alpha,
            phase: self.profile.phase() as u8,
            speed_scale: self.profile.speed_scale(),
            stop: self.profile.stop(),
            crouch: alpha * self.depth,
            step_target,
            step: None,
            protective: None,
            speed_floor: if self.profile.phase() == StopWalkPhase::Idle
                && self.since_ahead <= self.cfg.forward_hold_s
            {
                1.0
            } else {
                0.0
            },
        }
    }

    fn force_trigger(&mut self) {
        self.profile.force();
    }
}

/// Factory of `stop_walk`.
pub struct StopWalkFactory;

impl PluginFactory for StopWalkFactory {
    const NAME: &'static str = "stop_walk";
    const DESCRIPTION: &'static str = "reflex: stop, crouch, wait for standstill, stand up on strong instability (paper §IV, Fig. 6)";
    type Config = StopWalkConfig;
    type Output = Box<dyn Reflex>;

    fn build(cfg: StopWalkConfig, _ctx: &BuildContext<'_>) -> Result<Self::Output, ConfigError> {
        Ok(Box::new(StopWalk::new(cfg)))
    }
}

inventory::submit!(PluginRegistration::of::<StopWalkFactory>());

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ahead_is_along_the_sagittal_walking_direction() {
        let pushed_forward = [0.03, 0.01];
        assert_eq!(ahead_along_walking(pushed_forward, [0.5, 0.0, 0.0]), 0.03);
        assert_eq!(ahead_along_walking(pushed_forward, [-0.3, 0.0, 0.0]), -0.03);
        let pushed_backward = [-0.03, 0.0];
        assert_eq!(ahead_along_walking(pushed_backward, [-0.3, 0.0, 0.0]), 0.03);
        // Sideways, turning or on the spot: forward, as before the backward rule.
        for speed in [[0.0, 0.25, 0.0], [0.0, 0.0, 0.5], [0.0; 3]] {
            assert_eq!(ahead_along_walking(pushed_forward, speed), 0.03);
        }
    }
}
