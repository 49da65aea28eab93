//! `stop_walk`: the reflex for strong instability (method.md §4.2). Above ε2 it stops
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
    PluginRegistration, Reflex, ReflexOutput, SignalId,
};

use crate::standstill_indicator::{StandstillIndicator, StandstillParams};
use crate::stop_walk_profile::{StopWalkParams, StopWalkPhase, StopWalkProfile};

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
    /// `Dynamic(signal: "cp.dynamic_stability", reference_distance: 0.03, min_depth: 0.2, max_depth: 1.0)`.
    pub crouch: CrouchMode,
}

impl Default for StopWalkConfig {
    fn default() -> Self {
        Self {
            indicator: "attitude".into(),
            profile: StopWalkParams::default(),
            standstill: StandstillParams::default(),
            crouch: CrouchMode::default(),
        }
    }
}

impl Validate for StopWalkConfig {
    fn validate(&self) -> Result<(), FieldError> {
        self.profile.validate()?;
        self.standstill.validate()?;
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
    standstill: StandstillIndicator,
    depth: f64,
}

impl StopWalk {
    /// A reflex with this config (wired by `init`).
    pub fn new(cfg: StopWalkConfig) -> Self {
        Self {
            profile: StopWalkProfile::new(cfg.profile.clone()),
            standstill: StandstillIndicator::new(cfg.standstill.clone()),
            depth: match cfg.crouch {
                CrouchMode::Fixed { depth } => depth,
                CrouchMode::Dynamic { min_depth, .. } => min_depth,
            },
            cfg,
            indicator: 0,
            margin: None,
        }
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
        ]
    }

    fn init(&mut self, ctx: &InitContext<'_>) -> Result<(), PluginError> {
        self.indicator = ctx.indicator(&self.cfg.indicator)?;
        if let CrouchMode::Dynamic { signal, .. } = &self.cfg.crouch {
            self.margin = Some(ctx.signal(signal)?);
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
        self.profile.update(tau, standstill, obs.dt);
        match self.profile.phase() {
            StopWalkPhase::Activate => self.depth = self.dynamic_depth(obs),
            StopWalkPhase::Idle => self.depth = self.dynamic_depth(obs),
            _ => {}
        }
        let alpha = self.profile.alpha();
        out[0] = standstill;
        out[1] = self.depth;
        out[2] = f64::from(u8::from(self.profile.blocked()));
        out[3] = self.profile.speed_scale();
        ReflexOutput {
            activation: alpha,
            phase: self.profile.phase() as u8,
            speed_scale: self.profile.speed_scale(),
            stop: self.profile.stop(),
            crouch: alpha * self.depth,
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
