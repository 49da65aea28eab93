//! A custom instability indicator defined outside the library, registered with
//! `inventory::submit!`, selected by name in a scenario, and run.
//!
//! Copy this file to start your own indicator:
//! `cargo run --release --example custom_indicator`.
//!
//! The indicator, `gyro_energy`, is deliberately simple: it low-pass filters the
//! squared trunk angular rate and maps it through a sigmoid. It reads only the raw
//! gyro, which any robot with an IMU has.

use serde::{Deserialize, Serialize};
use upright_core::config::{ConfigError, Validate, check};
use upright_core::{
    BuildContext, FieldError, InitContext, InstabilityIndicator, Observation, PluginError,
    PluginFactory, PluginRegistration, Scenario,
};

/// Config of `gyro_energy`. `deny_unknown_fields` makes typos an error; `default`
/// lets a scenario leave out any field.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GyroEnergyConfig {
    /// Low-pass time constant, s (default 0.1).
    pub time_constant: f64,
    /// Rate magnitude at which τ = 0.5, rad/s (default 1.5).
    pub threshold: f64,
    /// Sigmoid width, rad/s (default 0.3).
    pub width: f64,
}

impl Default for GyroEnergyConfig {
    fn default() -> Self {
        Self {
            time_constant: 0.1,
            threshold: 1.5,
            width: 0.3,
        }
    }
}

impl Validate for GyroEnergyConfig {
    fn validate(&self) -> Result<(), FieldError> {
        check::positive("time_constant", self.time_constant)?;
        check::positive("threshold", self.threshold)?;
        check::positive("width", self.width)
    }
}

/// The indicator's state. `Clone` lets trials branch from a saved state.
#[derive(Clone)]
pub struct GyroEnergy {
    cfg: GyroEnergyConfig,
    alpha: f64,
    energy: f64,
}

impl InstabilityIndicator for GyroEnergy {
    fn signal_names(&self) -> Vec<String> {
        vec!["rate_rms".into()]
    }

    fn init(&mut self, ctx: &InitContext<'_>) -> Result<(), PluginError> {
        // Convert the time constant to a per-tick factor for this control rate.
        self.alpha = 1.0 - (-ctx.control_dt / self.cfg.time_constant).exp();
        Ok(())
    }

    fn update(&mut self, obs: &Observation, out: &mut [f64]) -> f64 {
        let (r, p) = (obs.raw.imu.gyro_roll, obs.raw.imu.gyro_pitch);
        let sq = r * r + p * p;
        if sq.is_finite() {
            self.energy += self.alpha * (sq - self.energy);
        }
        let rms = self.energy.sqrt();
        out[0] = rms;
        1.0 / (1.0 + (-(rms - self.cfg.threshold) / self.cfg.width).exp())
    }
}

/// The factory: name, description, config type and constructor.
pub struct GyroEnergyFactory;

impl PluginFactory for GyroEnergyFactory {
    const NAME: &'static str = "gyro_energy";
    const DESCRIPTION: &'static str = "example: sigmoid of the low-passed trunk angular rate";
    type Config = GyroEnergyConfig;
    type Output = Box<dyn InstabilityIndicator>;

    fn build(cfg: GyroEnergyConfig, _ctx: &BuildContext<'_>) -> Result<Self::Output, ConfigError> {
        Ok(Box::new(GyroEnergy {
            cfg,
            alpha: 0.0,
            energy: 0.0,
        }))
    }
}

inventory::submit!(PluginRegistration::of::<GyroEnergyFactory>());

/// A scenario that selects the indicator by name.
const SCENARIO: &str = r#"Scenario(
    name: "custom_indicator",
    robot: (type: "synthetic"),
    indicators: [(id: "energy", type: "gyro_energy", config: (threshold: 0.6))],
    command: [(t: 0.0, target: (0.0, 0.0, 0.0)), (t: 2.0, target: (0.5, 0.0, 0.0))],
    disturbances: [Push(at: 6.0, point: "trunk_left", impulse: 0.6)],
    duration: 10.0,
    seed: 7,
)"#;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // With a scenario file as argument, run that instead, with this plugin
    // registered: e.g. the comparative matrix with the custom plugin added by name,
    // `cargo run --release --example custom_indicator -- examples/matrix_custom.ron --quick`.
    if upright::run_scenario_from_args()? {
        return Ok(());
    }
    let scenario = Scenario::from_str_at(
        SCENARIO,
        std::path::Path::new("examples/custom_indicator.ron"),
    )?;
    let out = upright::single_run::run_single(
        &scenario,
        &upright::single_run::RunOptions {
            out_dir: Some("out/custom_indicator".into()),
            ..Default::default()
        },
    )?;
    print!("{}", upright::single_run::format_summary(&out.summary));
    let tau = out
        .series
        .column("energy.tau")
        .ok_or("energy.tau was not recorded")?;
    let peak = tau.iter().copied().fold(0.0, f64::max);
    println!(
        "energy.tau recorded over {} ticks, peak {peak:.2}",
        tau.len()
    );
    println!("wrote {}", out.out_dir.display());
    Ok(())
}
