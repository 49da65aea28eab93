//! `slow_down`: the reflex for mild instability (docs/method.md §4.1). It scales the gait
//! target speed by `1 − α/2` with α from [`SlowDownProfile`], driven by the τ of the
//! indicator named in its config.

use serde::{Deserialize, Serialize};
use upright_core::config::{ConfigError, Validate};
use upright_core::{
    BuildContext, FieldError, InitContext, Observation, PluginError, PluginFactory,
    PluginRegistration, Reflex, ReflexOutput,
};

use crate::slow_down_profile::{SlowDownParams, SlowDownProfile};

/// Config of `slow_down`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SlowDownConfig {
    /// Id of the indicator whose τ drives the reflex (default "attitude").
    pub indicator: String,
    /// The activation profile (the paper's values by default).
    pub profile: SlowDownParams,
}

impl Default for SlowDownConfig {
    fn default() -> Self {
        Self {
            indicator: "attitude".into(),
            profile: SlowDownParams::default(),
        }
    }
}

impl Validate for SlowDownConfig {
    fn validate(&self) -> Result<(), FieldError> {
        self.profile.validate()
    }
}

/// The reflex.
#[derive(Clone, Debug)]
pub struct SlowDown {
    cfg: SlowDownConfig,
    indicator: usize,
    profile: SlowDownProfile,
}

impl SlowDown {
    /// A reflex with this config (wired by `init`).
    pub fn new(cfg: SlowDownConfig) -> Self {
        Self {
            profile: SlowDownProfile::new(cfg.profile.clone()),
            cfg,
            indicator: 0,
        }
    }
}

impl Reflex for SlowDown {
    fn signal_names(&self) -> Vec<String> {
        vec!["alpha_max".into(), "tau_max".into(), "speed_scale".into()]
    }

    fn init(&mut self, ctx: &InitContext<'_>) -> Result<(), PluginError> {
        self.indicator = ctx.indicator(&self.cfg.indicator)?;
        Ok(())
    }

    fn update(&mut self, obs: &Observation, out: &mut [f64]) -> ReflexOutput {
        let tau = obs.tau.get(self.indicator).copied().unwrap_or(0.0);
        self.profile.update(tau, obs.dt);
        out[0] = self.profile.alpha_max();
        out[1] = self.profile.tau_max();
        out[2] = self.profile.speed_scale();
        ReflexOutput {
            activation: self.profile.alpha(),
            phase: self.profile.phase() as u8,
            speed_scale: self.profile.speed_scale(),
            ..ReflexOutput::IDLE
        }
    }
}

/// Factory of `slow_down`.
pub struct SlowDownFactory;

impl PluginFactory for SlowDownFactory {
    const NAME: &'static str = "slow_down";
    const DESCRIPTION: &'static str =
        "reflex: scale the gait speed by 1 − α/2 on mild instability (paper §IV, Fig. 5)";
    type Config = SlowDownConfig;
    type Output = Box<dyn Reflex>;

    fn build(cfg: SlowDownConfig, _ctx: &BuildContext<'_>) -> Result<Self::Output, ConfigError> {
        Ok(Box::new(SlowDown::new(cfg)))
    }
}

inventory::submit!(PluginRegistration::of::<SlowDownFactory>());
