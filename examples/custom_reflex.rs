//! A custom reflex defined outside the library, registered with `inventory::submit!`,
//! selected by name in a scenario, and run.
//!
//! Copy this file to start your own reflex:
//! `cargo run --release --example custom_reflex`.
//!
//! The reflex, `freeze`, stops walking for a fixed hold time whenever the indicator
//! it watches rises above a threshold, then releases.

use serde::{Deserialize, Serialize};
use upright_core::config::{ConfigError, Validate, check};
use upright_core::{
    BuildContext, FieldError, InitContext, Observation, PluginError, PluginFactory,
    PluginRegistration, Reflex, ReflexOutput, Scenario,
};

/// Config of `freeze`.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FreezeConfig {
    /// Id of the indicator to watch (default "tilt").
    pub indicator: String,
    /// τ above which the reflex fires (default 0.5).
    pub threshold: f64,
    /// How long to stay stopped, s (default 1.5).
    pub hold: f64,
}

impl Default for FreezeConfig {
    fn default() -> Self {
        Self {
            indicator: "tilt".into(),
            threshold: 0.5,
            hold: 1.5,
        }
    }
}

impl Validate for FreezeConfig {
    fn validate(&self) -> Result<(), FieldError> {
        check::in_open_range("threshold", self.threshold, 0.0, 1.0)?;
        check::positive("hold", self.hold)
    }
}

/// The reflex's state.
#[derive(Clone)]
pub struct Freeze {
    cfg: FreezeConfig,
    indicator: usize,
    remaining: f64,
}

impl Reflex for Freeze {
    fn init(&mut self, ctx: &InitContext<'_>) -> Result<(), PluginError> {
        // Resolve the watched indicator once; a wrong id is reported with the list.
        self.indicator = ctx.indicator(&self.cfg.indicator)?;
        Ok(())
    }

    fn update(&mut self, obs: &Observation, _out: &mut [f64]) -> ReflexOutput {
        if obs.tau[self.indicator] > self.cfg.threshold {
            self.remaining = self.cfg.hold;
        }
        if self.remaining <= 0.0 {
            return ReflexOutput::IDLE;
        }
        self.remaining -= obs.dt;
        ReflexOutput {
            activation: 1.0,
            phase: 1,
            stop: true,
            crouch: 0.5,
            ..ReflexOutput::IDLE
        }
    }

    fn force_trigger(&mut self) {
        self.remaining = self.cfg.hold;
    }
}

/// The factory.
pub struct FreezeFactory;

impl PluginFactory for FreezeFactory {
    const NAME: &'static str = "freeze";
    const DESCRIPTION: &'static str = "example: stop for a fixed time when an indicator fires";
    type Config = FreezeConfig;
    type Output = Box<dyn Reflex>;

    fn build(cfg: FreezeConfig, _ctx: &BuildContext<'_>) -> Result<Self::Output, ConfigError> {
        Ok(Box::new(Freeze {
            cfg,
            indicator: 0,
            remaining: 0.0,
        }))
    }
}

inventory::submit!(PluginRegistration::of::<FreezeFactory>());

/// A scenario that selects the reflex by name, watching a library indicator.
const SCENARIO: &str = r#"Scenario(
    name: "custom_reflex",
    robot: (type: "synthetic"),
    indicators: [(id: "tilt", type: "tilt_threshold", config: (gyro_limit: 0.4))],
    reflexes: [(id: "freeze", type: "freeze", config: (indicator: "tilt", hold: 2.0))],
    command: [(t: 0.0, target: (0.0, 0.0, 0.0)), (t: 2.0, target: (0.5, 0.0, 0.0))],
    disturbances: [Push(at: 6.0, point: "trunk_left", impulse: 0.8)],
    duration: 12.0,
    seed: 7,
)"#;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // With a scenario file as argument, run that instead, with this plugin
    // registered: e.g. the comparative matrix with the custom plugin added by name,
    // `cargo run --release --example custom_reflex -- examples/matrix_custom.ron --quick`.
    if upright::run_scenario_from_args()? {
        return Ok(());
    }
    let scenario =
        Scenario::from_str_at(SCENARIO, std::path::Path::new("examples/custom_reflex.ron"))?;
    let out = upright::single_run::run_single(
        &scenario,
        &upright::single_run::RunOptions {
            out_dir: Some("out/custom_reflex".into()),
            ..Default::default()
        },
    )?;
    print!("{}", upright::single_run::format_summary(&out.summary));
    let act = out
        .series
        .column("freeze.activation")
        .ok_or("freeze.activation was not recorded")?;
    let active = act.iter().filter(|&&a| a > 0.0).count();
    println!(
        "freeze.activation recorded: active in {active} of {} ticks",
        act.len()
    );
    if active == 0 {
        return Err("the custom reflex never activated".into());
    }
    println!("wrote {}", out.out_dir.display());
    Ok(())
}
