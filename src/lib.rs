//! # upright
//!
//! The command-line program and experiment runner of upright. The binary `upright`
//! is a thin layer over this library, so integration tests can call the same code.

pub mod attitude_quality;
pub mod error;
pub mod experiment;
pub mod learn;
pub mod output_files;
pub mod plot;
pub mod single_run;

use upright_core::{Registry, RegistryError, Scenario, ScenarioError};

pub use error::AppError;

// The plugin crates register with `inventory`; they must be linked to be collected.
use upright_plugins as _;
use upright_robots as _;

/// The built-in default scenario (`scenarios/demo.ron`), used when `upright` runs
/// without arguments.
pub const DEFAULT_SCENARIO: &str = include_str!("../scenarios/demo.ron");
/// Path the built-in scenario is reported under.
pub const DEFAULT_SCENARIO_PATH: &str = "scenarios/demo.ron";

/// The registry of every plugin linked into upright (core, plugins, robots and
/// whatever else the binary links).
///
/// # Errors
/// If two plugins share a name.
pub fn registry() -> Result<&'static Registry, RegistryError> {
    Registry::global()
}

/// Loads a scenario file; `None` gives the built-in default scenario.
///
/// # Errors
/// A located [`ScenarioError`].
pub fn load_scenario(path: Option<&std::path::Path>) -> Result<Scenario, ScenarioError> {
    match path {
        Some(p) => Scenario::from_file(p),
        None => Scenario::from_str_at(
            DEFAULT_SCENARIO,
            std::path::Path::new(DEFAULT_SCENARIO_PATH),
        ),
    }
}
